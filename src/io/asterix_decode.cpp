// ASTERIX data-block and record decoding (see ssrbias/io/asterix.hpp): the
// block framing, the record's dispatch to its category's decoder
// (asterix_cat*.cpp, over the FSPEC walk of asterix_uap.hpp) and the messages.
#include "ssrbias/io/asterix.hpp"

#include "asterix_fields.hpp"
#include "asterix_uap.hpp"

#include <cstdio>
#include <string>

namespace ssrbias::io::asterix {
namespace {

using detail::Fault;
using detail::U16;
using detail::Uap;

std::string ItemName(const Uap& uap, int frn) {
  char cat[8];
  std::snprintf(cat, sizeof cat, "I%03d/", uap.category);
  std::string s = cat;
  if (frn >= 1 && frn <= uap.frns && uap.entries[frn - 1].name[0] != '\0') {
    s += uap.entries[frn - 1].name;
  } else {
    s += "FRN" + std::to_string(frn);
  }
  return s;
}

[[gnu::cold]] [[gnu::noinline]] std::string Describe(const Uap& uap, const Fault& f) {
  switch (f.error) {
    case Error::kFspecTruncated: return "FSPEC runs past the block (" + std::to_string(f.left) + " bytes left)";
    case Error::kFspecTooLong:
      return "FSPEC longer than the UAP (" + std::to_string((uap.frns + 6) / 7) + " octets)";
    case Error::kItemTruncated:
      return ItemName(uap, f.frn) + " needs " + std::to_string(f.need) + " bytes, " + std::to_string(f.left) +
             " left";
    case Error::kBadExplicitLength: return ItemName(uap, f.frn) + " has length octet 0";
    case Error::kUndefinedItem:
      if (f.frn == 0) return "empty FSPEC (no item)";
      if (f.frn > uap.frns) return "FSPEC bit of FRN " + std::to_string(f.frn) + " beyond the UAP";
      return f.absent ? "FSPEC bit of undefined FRN " + std::to_string(f.frn)
                      : ItemName(uap, f.frn) + " marks an undefined subfield";
    default: break;
  }
  return ToString(f.error);
}

const char* CategoryName(int cat) {
  switch (cat) {
    case 1: return "CAT001";
    case 21: return "CAT021";
    case 34: return "CAT034";
    case 48: return "CAT048";
    case 62: return "CAT062";
    case 63: return "CAT063";
    default: return "CAT";
  }
}

}  // namespace

bool KnownCategory(int cat) { return detail::UapOf(cat) != nullptr; }

bool DecodeRecord(Category category, std::span<const std::uint8_t> bytes, Record* out,
                  std::size_t* used, Error* error, std::string* what) {
  const int cat = static_cast<int>(category);
  const Uap* uap = detail::UapOf(cat);
  if (category == Category::kCat001 && uap != nullptr) uap = &detail::Cat001UapOf(bytes.data(), bytes.size());
  if (uap == nullptr) {
    *error = Error::kUnknownCategory;
    *what = "no UAP for category " + std::to_string(cat);
    return false;
  }
  out->category = category;
  const std::uint8_t* p = bytes.data();
  const std::size_t n = bytes.size();
  Fault fault;
  bool ok = false;
  switch (category) {
    case Category::kCat001: ok = detail::DecodeCat001(*uap, p, n, used, &fault, &out->cat001); break;
    case Category::kCat048: ok = detail::DecodeCat048(*uap, p, n, used, &fault, &out->cat048); break;
    case Category::kCat034: ok = detail::DecodeCat034(*uap, p, n, used, &fault, &out->cat034); break;
    case Category::kCat062: ok = detail::DecodeCat062(*uap, p, n, used, &fault, &out->cat062); break;
    case Category::kCat021: ok = detail::DecodeCat021(*uap, p, n, used, &fault, &out->cat021); break;
    case Category::kCat063: ok = detail::DecodeCat063(*uap, p, n, used, &fault, &out->cat063); break;
  }
  if (ok) [[likely]] return true;
  *error = fault.error;
  *what = Describe(*uap, fault);
  return false;
}

std::optional<double> Record::time_of_day_s() const {
  if (whole_block) return std::nullopt;
  switch (category) {
    case Category::kCat001: return std::nullopt;  // I001/141 is truncated (ExpandTruncatedTime needs a reference)
    case Category::kCat048: return cat048.time_of_day_s;
    case Category::kCat034: return cat034.time_of_day_s;
    case Category::kCat062: return cat062.time_of_day_s;
    case Category::kCat021: return cat021.position_time_s();
    case Category::kCat063: return cat063.time_of_day_s;
  }
  return std::nullopt;
}

const char* ToString(Error e) {
  switch (e) {
    case Error::kBlockTooShort: return "block_too_short";
    case Error::kBlockLengthTooSmall: return "block_length_too_small";
    case Error::kBlockLengthPastEnd: return "block_length_past_end";
    case Error::kUnknownCategory: return "unknown_category";
    case Error::kFspecTruncated: return "fspec_truncated";
    case Error::kFspecTooLong: return "fspec_too_long";
    case Error::kUndefinedItem: return "undefined_item";
    case Error::kItemTruncated: return "item_truncated";
    case Error::kBadExplicitLength: return "bad_explicit_length";
    case Error::kFrameTruncated: return "frame_truncated";
    case Error::kFrameCorrupt: return "frame_corrupt";
    case Error::kCount: break;
  }
  return "unknown";
}

std::uint64_t DecodeStats::total_errors() const {
  std::uint64_t n = 0;
  for (int i = 0; i < static_cast<int>(Error::kCount); ++i) {
    if (i != static_cast<int>(Error::kUnknownCategory)) n += errors[static_cast<std::size_t>(i)];
  }
  return n;
}

// ------------------------------------------------------------ BlockDecoder

BlockDecoder::BlockDecoder(std::string name) : name_(std::move(name)) {}

void BlockDecoder::Reset(std::span<const std::uint8_t> bytes, std::uint64_t offset, double frame_time_s) {
  frame_ = bytes;
  frame_offset_ = offset;
  frame_time_s_ = frame_time_s;
  pos_ = 0;
  block_end_ = 0;
  rec_pos_ = 0;
  category_ = -1;
  pass_end_ = 0;
  stopped_at_ = kNotStopped;
}

void BlockDecoder::Report(Error e, std::uint64_t offset, int category, const std::string& what) {
  ++stats_.errors[static_cast<std::size_t>(e)];
  if (!on_issue_) return;
  Issue issue;
  issue.error = e;
  issue.offset = offset;
  issue.category = category;
  issue.message = name_ + ": byte " + std::to_string(offset) + ": " + what;
  on_issue_(issue);
}

// Starts the block at pos_. false when the frame holds no further block;
// true otherwise (block_end_ == 0 when the block was stepped over).
bool BlockDecoder::StartBlock() {
  block_end_ = 0;
  if (pos_ >= frame_.size()) return false;
  const std::size_t remaining = frame_.size() - pos_;
  const std::uint64_t at = frame_offset_ + pos_;
  if (remaining < 3) {
    Report(Error::kBlockTooShort, at, -1,
           std::to_string(remaining) + " trailing byte(s) cannot hold a data block; skipped");
    stopped_at_ = pos_;
    pos_ = frame_.size();
    return false;
  }
  const int cat = frame_[pos_];
  const std::size_t len = U16(frame_.data() + pos_ + 1);
  if (len < 3) {
    Report(Error::kBlockLengthTooSmall, at, cat,
           "data block CAT " + std::to_string(cat) + " with LEN " + std::to_string(len) +
               " (< 3); rest of the frame (" + std::to_string(remaining) + " bytes) skipped");
    stopped_at_ = pos_;
    pos_ = frame_.size();
    return false;
  }
  if (len > remaining) {
    Report(Error::kBlockLengthPastEnd, at, cat,
           "data block CAT " + std::to_string(cat) + " LEN " + std::to_string(len) + " runs past the end (" +
               std::to_string(remaining) + " bytes left); skipped");
    stopped_at_ = pos_;
    pos_ = frame_.size();
    return false;
  }
  ++stats_.blocks;
  if (pass_blocks_ && cat != static_cast<int>(Category::kCat048)) {
    pass_begin_ = pos_;
    pass_end_ = pos_ + len;
  }
  if (!KnownCategory(cat)) {
    ++stats_.blocks_skipped_by_category[static_cast<std::size_t>(cat)];
    ++stats_.errors[static_cast<std::size_t>(Error::kUnknownCategory)];
    if (!unknown_reported_[static_cast<std::size_t>(cat)]) {
      unknown_reported_[static_cast<std::size_t>(cat)] = true;
      if (on_issue_) {
        Issue issue;
        issue.error = Error::kUnknownCategory;
        issue.offset = at;
        issue.category = cat;
        issue.message = name_ + ": byte " + std::to_string(at) + ": data block of category " +
                        std::to_string(cat) + " not decoded here; its blocks are " +
                        (pass_blocks_ ? "passed through unchanged" : "skipped by LEN") + " (reported once)";
        on_issue_(issue);
      }
    }
    pos_ += len;
    return true;
  }
  if (len == 3) {
    Report(Error::kBlockLengthTooSmall, at, cat, std::string(CategoryName(cat)) + " data block holds no record");
    pos_ += len;
    return true;
  }
  category_ = cat;
  rec_pos_ = pos_ + 3;
  block_end_ = pos_ + len;
  pos_ += len;
  return true;
}

bool BlockDecoder::Next(Record* out) {
  for (;;) {
    if (pass_end_ != 0) {  // the whole block first, then its records
      out->category = static_cast<Category>(frame_[pass_begin_]);
      out->whole_block = true;
      out->offset = frame_offset_ + pass_begin_;
      out->bytes = frame_.subspan(pass_begin_, pass_end_ - pass_begin_);
      out->frame_time_s = frame_time_s_;
      out->time_s = std::numeric_limits<double>::quiet_NaN();
      pass_end_ = 0;
      return true;
    }
    if (block_end_ == 0 || rec_pos_ >= block_end_) {
      if (!StartBlock()) return false;
      continue;
    }
    std::size_t used = 0;
    Error error = Error::kCount;
    std::string what;
    const auto bytes = frame_.subspan(rec_pos_, block_end_ - rec_pos_);
    if (!DecodeRecord(static_cast<Category>(category_), bytes, out, &used, &error, &what)) {
      Report(error, frame_offset_ + rec_pos_, category_,
             std::string(CategoryName(category_)) + " record: " + what + "; rest of the block (" +
                 std::to_string(block_end_ - rec_pos_) + " bytes) skipped");
      rec_pos_ = block_end_;
      continue;
    }
    out->whole_block = false;
    out->offset = frame_offset_ + rec_pos_;
    out->bytes = bytes.first(used);
    out->frame_time_s = frame_time_s_;
    out->time_s = std::numeric_limits<double>::quiet_NaN();
    rec_pos_ += used;
    ++stats_.records;
    ++stats_.records_by_category[static_cast<std::size_t>(category_)];
    return true;
  }
}

}  // namespace ssrbias::io::asterix
