// The CAT001 plot encoder (see ssrbias/io/asterix_encode.hpp), over the field
// definitions the CAT001 decoder reads (asterix_fields.hpp).
#include "ssrbias/io/asterix_encode.hpp"

#include "asterix_fields.hpp"
#include "asterix_record_builder.hpp"

namespace ssrbias::io::asterix {
namespace {

using detail::Fail;
using detail::RecordBuilder;

std::uint32_t Descriptor001Byte(const Cat001Descriptor& d) {  // I001/020 first octet
  return (d.track ? 0x80U : 0U) | (d.sim ? 0x40U : 0U) | (std::uint32_t{d.ssrpsr} << 4) | (d.ant2 ? 0x08U : 0U) |
         (d.spi ? 0x04U : 0U) | (d.rab ? 0x02U : 0U) | (d.has_second_octet ? 1U : 0U);
}

}  // namespace

bool EncodeCat001(const Cat001Report& r, std::vector<std::uint8_t>* out, std::string* error) {
  RecordBuilder b;
  if (r.source) {  // I001/010
    b.Item(1);
    b.Byte(r.source->sac);
    b.Byte(r.source->sic);
  }
  if (r.descriptor) {  // I001/020
    const Cat001Descriptor& d = *r.descriptor;
    if (d.track) return Fail(error, "I001/020: TYP track (only plots are encoded)");
    if (d.ssrpsr > 3 || d.ds1ds2 > 3) return Fail(error, "I001/020: SSR/PSR or DS1/DS2 > 3");
    b.Item(2);
    b.Byte(Descriptor001Byte(d));
    if (d.has_second_octet) {
      b.Byte((d.tst ? 0x80U : 0U) | (std::uint32_t{d.ds1ds2} << 5) | (d.me ? 0x10U : 0U) | (d.mi ? 0x08U : 0U));
    }
  }
  if ((r.range_m || r.azimuth_deg) &&
      !detail::PutPolar(&b, 3, r.range_m, r.azimuth_deg, detail::kRho128Lsb, "I001/040", error)) {
    return false;
  }
  if (r.mode_3a) {  // I001/070
    if (r.mode_3a->code > 07777) return Fail(error, "I001/070: Mode 3/A code beyond 7777 octal");
    b.Item(4);
    b.U16(detail::Mode3ABits(*r.mode_3a));
  }
  if (r.flight_level && !detail::PutModeC(&b, 5, *r.flight_level, r.flight_level_not_validated,
                                          r.flight_level_garbled, "I001/090", error)) {
    return false;
  }
  if (r.truncated_time_s) {  // I001/141
    std::int64_t raw = 0;
    if (!detail::Quantise(*r.truncated_time_s, detail::kTodLsb, 0, 65535, &raw)) {
      return Fail(error, "I001/141: truncated time outside [0, 512) s");
    }
    b.Item(7);
    b.U16(static_cast<std::uint32_t>(raw));
  }
  b.AppendTo(out);
  return true;
}

}  // namespace ssrbias::io::asterix
