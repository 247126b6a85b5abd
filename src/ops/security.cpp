// dds.security start-up check (security.hpp). OpenSSL 3 C API; the same
// library Fast DDS's security plugins link (libssl3/libcrypto3 on Debian 12),
// so what passes here is what the plugins accept — and a failure names the
// file and the reason instead of Fast DDS's "cannot create participant".
#include "ssrbias/ops/security.hpp"

#include <openssl/bio.h>
#include <openssl/err.h>
#include <openssl/pem.h>
#include <openssl/pkcs7.h>
#include <openssl/x509.h>
#include <openssl/x509_vfy.h>

#include <cerrno>
#include <cstdio>
#include <cstring>
#include <ctime>
#include <time.h>
#include <filesystem>
#include <fstream>
#include <memory>

namespace ssrbias::ops {
namespace {

template <class T, void (*F)(T*)>
struct Deleter {
  void operator()(T* p) const { F(p); }
};
using Bio = std::unique_ptr<BIO, Deleter<BIO, BIO_free_all>>;
using Cert = std::unique_ptr<X509, Deleter<X509, X509_free>>;
using Key = std::unique_ptr<EVP_PKEY, Deleter<EVP_PKEY, EVP_PKEY_free>>;
using Store = std::unique_ptr<X509_STORE, Deleter<X509_STORE, X509_STORE_free>>;
using StoreCtx = std::unique_ptr<X509_STORE_CTX, Deleter<X509_STORE_CTX, X509_STORE_CTX_free>>;
using Pkcs7 = std::unique_ptr<PKCS7, Deleter<PKCS7, PKCS7_free>>;

[[noreturn]] void Fail(const char* key, const std::string& file, const std::string& reason) {
  ERR_clear_error();
  throw SecurityError(std::string("dds.security.") + key + " " + file + ": " + reason);
}

// The last OpenSSL error as text ("" when none).
std::string OpenSslReason() {
  const unsigned long e = ERR_get_error();
  ERR_clear_error();
  if (e == 0) return {};
  char buf[256];
  ERR_error_string_n(e, buf, sizeof buf);
  return buf;
}

// Opens `file` for reading: exists, is a regular file, is readable.
Bio Open(const char* key, const std::string& file) {
  std::error_code ec;
  if (!std::filesystem::exists(file, ec)) Fail(key, file, "no such file");
  if (std::filesystem::is_directory(file, ec)) Fail(key, file, "is a directory");
  {
    std::ifstream probe(file, std::ios::binary);
    if (!probe) Fail(key, file, std::string("cannot read: ") + std::strerror(errno));
  }
  Bio bio(BIO_new_file(file.c_str(), "r"));
  if (!bio) Fail(key, file, "cannot read: " + OpenSslReason());
  return bio;
}

Cert ReadCertificate(const char* key, const std::string& file) {
  Bio bio = Open(key, file);
  Cert cert(PEM_read_bio_X509(bio.get(), nullptr, nullptr, nullptr));
  if (!cert) Fail(key, file, "not a PEM X.509 certificate");
  return cert;
}

std::string Time(const ASN1_TIME* t) {
  struct tm tm {};
  if (ASN1_TIME_to_tm(t, &tm) != 1) return "?";
  char buf[64];
  std::strftime(buf, sizeof buf, "%Y-%m-%d %H:%M:%S UTC", &tm);
  return buf;
}

Store StoreOf(const char* key, const std::string& file, X509* ca) {
  Store store(X509_STORE_new());
  if (!store || X509_STORE_add_cert(store.get(), ca) != 1) Fail(key, file, "cannot load into a store: " + OpenSslReason());
  return store;
}

// A certificate's validity dates against now.
void CheckDates(const char* key, const std::string& file, X509* cert) {
  if (X509_cmp_current_time(X509_get0_notBefore(cert)) > 0) {
    Fail(key, file, "not valid before " + Time(X509_get0_notBefore(cert)));
  }
  if (X509_cmp_current_time(X509_get0_notAfter(cert)) < 0) {
    Fail(key, file, "expired on " + Time(X509_get0_notAfter(cert)));
  }
}

// An S/MIME document (openssl smime -sign -text) signed by `ca`; returns the
// signed text.
std::string CheckSigned(const char* key, const std::string& file, X509_STORE* store, const std::string& ca_file) {
  Bio in = Open(key, file);
  BIO* content = nullptr;
  Pkcs7 p7(SMIME_read_PKCS7(in.get(), &content));
  Bio content_owner(content);
  if (!p7) Fail(key, file, "not an S/MIME signed document (sign it: openssl smime -sign -text ...)");
  Bio out(BIO_new(BIO_s_mem()));
  if (PKCS7_verify(p7.get(), nullptr, store, content, out.get(), PKCS7_TEXT) != 1) {
    const std::string why = OpenSslReason();
    Fail(key, file, "signature does not verify against dds.security.permissions_ca " + ca_file +
                        (why.empty() ? std::string() : " (" + why + ")"));
  }
  char* data = nullptr;
  const long n = BIO_get_mem_data(out.get(), &data);
  return n > 0 ? std::string(data, static_cast<std::size_t>(n)) : std::string();
}

std::string Subject(X509* cert) {
  Bio out(BIO_new(BIO_s_mem()));
  X509_NAME_print_ex(out.get(), X509_get_subject_name(cert), 0, XN_FLAG_RFC2253);
  char* data = nullptr;
  const long n = BIO_get_mem_data(out.get(), &data);
  return n > 0 ? std::string(data, static_cast<std::size_t>(n)) : std::string();
}

// A distinguished name without the blanks around ',' and '=' (RFC 2253
// order kept: Fast DDS matches the grant's subject_name against the
// certificate's subject in that form, and fails silently otherwise).
std::string NormalisedName(const std::string& dn) {
  std::string out;
  for (std::size_t i = 0; i < dn.size(); ++i) {
    const char c = dn[i];
    if (c == ' ' || c == '\t' || c == '\n' || c == '\r') {
      const char prev = out.empty() ? ',' : out.back();
      std::size_t j = i;
      while (j < dn.size() && (dn[j] == ' ' || dn[j] == '\t' || dn[j] == '\n' || dn[j] == '\r')) ++j;
      const char next = j < dn.size() ? dn[j] : ',';
      if (prev == ',' || prev == '=' || next == ',' || next == '=') {
        i = j - 1;
        continue;
      }
    }
    out += c;
  }
  return out;
}

// The text between <tag> and </tag> from `from` on; npos when none.
std::size_t Element(const std::string& text, const std::string& tag, std::size_t from, std::string* value) {
  const std::string open = "<" + tag + ">";
  const std::string close = "</" + tag + ">";
  const std::size_t a = text.find(open, from);
  if (a == std::string::npos) return a;
  const std::size_t b = text.find(close, a);
  if (b == std::string::npos) return std::string::npos;
  *value = text.substr(a + open.size(), b - a - open.size());
  return b + close.size();
}

// "YYYY-MM-DDTHH:MM:SS" (UTC) against now: < 0 before, > 0 after.
int CompareToNow(const std::string& when) {
  struct tm tm {};
  if (strptime(when.c_str(), "%Y-%m-%dT%H:%M:%S", &tm) == nullptr) return 0;  // Fast DDS judges the format
  const std::time_t t = timegm(&tm);
  const std::time_t now = std::time(nullptr);
  return t < now ? -1 : (t > now ? 1 : 0);
}

// The permissions hold a grant for the certificate's subject, valid now.
void CheckGrant(const std::string& file, const std::string& text, X509* cert) {
  const std::string subject = Subject(cert);
  const std::string want = NormalisedName(subject);
  std::size_t at = 0;
  std::string name;
  while ((at = Element(text, "subject_name", at, &name)) != std::string::npos) {
    if (NormalisedName(name) != want) continue;
    std::string not_before, not_after;
    if (Element(text, "not_before", at, &not_before) != std::string::npos && CompareToNow(not_before) > 0) {
      Fail("permissions", file, "the grant of " + subject + " is not valid before " + not_before);
    }
    if (Element(text, "not_after", at, &not_after) != std::string::npos && CompareToNow(not_after) < 0) {
      Fail("permissions", file, "the grant of " + subject + " expired on " + not_after);
    }
    return;
  }
  Fail("permissions", file,
       "no grant whose subject_name is the certificate's subject \"" + subject +
           "\" (RFC 2253, as openssl x509 -noout -subject -nameopt RFC2253 prints it)");
}

}  // namespace

void CheckSecurityFiles(const io::DdsSecurityConfig& s) {
  ERR_clear_error();
  const Cert identity_ca = ReadCertificate("identity_ca", s.identity_ca);
  CheckDates("identity_ca", s.identity_ca, identity_ca.get());
  const Cert cert = ReadCertificate("certificate", s.certificate);
  CheckDates("certificate", s.certificate, cert.get());
  {
    const Store store = StoreOf("identity_ca", s.identity_ca, identity_ca.get());
    StoreCtx ctx(X509_STORE_CTX_new());
    if (!ctx || X509_STORE_CTX_init(ctx.get(), store.get(), cert.get(), nullptr) != 1) {
      Fail("certificate", s.certificate, "cannot verify: " + OpenSslReason());
    }
    if (X509_verify_cert(ctx.get()) != 1) {
      Fail("certificate", s.certificate,
           std::string("not signed by dds.security.identity_ca ") + s.identity_ca + " (" +
               X509_verify_cert_error_string(X509_STORE_CTX_get_error(ctx.get())) + ")");
    }
  }
  {
    Bio bio = Open("private_key", s.private_key);
    // A pass phrase callback that gives none: an encrypted key is refused
    // here (the daemon runs unattended; Fast DDS 2.9 has no pass phrase property).
    Key key(PEM_read_bio_PrivateKey(
        bio.get(), nullptr, [](char*, int, int, void*) { return 0; }, nullptr));
    if (!key) Fail("private_key", s.private_key, "not an unencrypted PEM private key");
    if (X509_check_private_key(cert.get(), key.get()) != 1) {
      Fail("private_key", s.private_key, "does not match dds.security.certificate " + s.certificate);
    }
  }
  const Cert permissions_ca = ReadCertificate("permissions_ca", s.permissions_ca);
  CheckDates("permissions_ca", s.permissions_ca, permissions_ca.get());
  const Store store = StoreOf("permissions_ca", s.permissions_ca, permissions_ca.get());
  CheckSigned("governance", s.governance, store.get(), s.permissions_ca);
  CheckGrant(s.permissions, CheckSigned("permissions", s.permissions, store.get(), s.permissions_ca), cert.get());
}

std::string CertificateSubject(const std::string& certificate_file) {
  Bio bio(BIO_new_file(certificate_file.c_str(), "r"));
  if (!bio) return {};
  Cert cert(PEM_read_bio_X509(bio.get(), nullptr, nullptr, nullptr));
  ERR_clear_error();
  return cert ? Subject(cert.get()) : std::string();
}

}  // namespace ssrbias::ops
