// Start-up check of the dds.security files, with OpenSSL's C API:
// Fast DDS would otherwise only say "cannot create participant", or worse,
// start and reject every peer. One line naming the key, the file and the
// reason, e.g.
//   dds.security.certificate /etc/ssrbias/pki/ssrbiasd.pem: expired on 2021-01-01 00:00:00 UTC
#pragma once

#include "ssrbias/io/config.hpp"

#include <stdexcept>
#include <string>

namespace ssrbias::ops {

class SecurityError : public std::runtime_error {
 public:
  using std::runtime_error::runtime_error;
};

/// Checks a resolved dds.security block (io::ResolveSecurityFiles): every file
/// exists and is readable; identity_ca and permissions_ca are PEM
/// certificates; the certificate is within its validity dates and verifies
/// against identity_ca; the private key is readable without a pass phrase and
/// is the certificate's; governance and permissions are S/MIME documents
/// whose signature verifies against permissions_ca, and the permissions hold
/// a grant for the certificate's subject that is valid now (Fast DDS fails
/// without a word otherwise). Throws SecurityError.
void CheckSecurityFiles(const io::DdsSecurityConfig& resolved);

/// The certificate's subject (RFC 2253 form, e.g. "CN=ssrbiasd,O=site"), for
/// the start-up log. Empty when it cannot be read.
std::string CertificateSubject(const std::string& certificate_file);

}  // namespace ssrbias::ops
