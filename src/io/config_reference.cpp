// The configuration reference's key tables, rewritten from ConfigKeys():
// the key, default and rule columns come from the key tables, the meaning
// column is the doc's own (docs/reference/configuration.md; the test
// ConfigReference.DocMatchesTheKeyTables keeps the two equal, the target
// `config-reference` rewrites the doc).
#include "ssrbias/io/config_keys.hpp"

#include <map>
#include <set>
#include <sstream>

namespace ssrbias::io {
namespace {

constexpr const char* kBegin = "<!-- keys: ";
constexpr const char* kBeginEnd = " -->";
constexpr const char* kEnd = "<!-- end keys -->";
constexpr const char* kHeader = "| key | default | rule | meaning |\n|---|---|---|---|\n";

std::string EscapePipes(const std::string& s) {
  std::string out;
  for (const char c : s) {
    if (c == '|') out += '\\';
    out += c;
  }
  return out;
}

// "radars[].position.x_m" → "radars".
std::string SectionOf(const std::string& path) {
  std::string s = path.substr(0, path.find('.'));
  if (s.size() > 2 && s.compare(s.size() - 2, 2, "[]") == 0) s.resize(s.size() - 2);
  return s;
}

std::string KeyCell(const ConfigKeyInfo& k) {
  return "`" + k.path + "`" + (k.projection.empty() ? "" : " (" + k.projection + ")");
}

std::string RuleCell(const ConfigKeyInfo& k) {
  if (k.type == "number" || k.type == "integer") return k.type + " in " + k.rule;
  if (k.rule.rfind(k.type, 0) == 0) return EscapePipes(k.rule);  // "non-empty string"
  return EscapePipes(k.type + ": " + k.rule);
}

std::string DefaultCell(const ConfigKeyInfo& k) {
  if (k.required) return "required";
  if (k.default_value.empty()) return "—";
  std::string cell = "`";
  cell += EscapePipes(k.default_value);
  cell += '`';
  return cell;
}

// The cells of a table row "| a | b \| c | d |" (escaped pipes kept).
std::vector<std::string> Cells(const std::string& line) {
  std::vector<std::string> cells;
  std::string cell;
  for (std::size_t i = 1; i < line.size(); ++i) {
    if (line[i] == '|' && line[i - 1] != '\\') {
      const std::size_t a = cell.find_first_not_of(' ');
      const std::size_t b = cell.find_last_not_of(' ');
      cells.push_back(a == std::string::npos ? std::string() : cell.substr(a, b - a + 1));
      cell.clear();
    } else {
      cell += line[i];
    }
  }
  return cells;
}

// One generated table: the rows of `section`, meanings from `old_rows`.
void WriteTable(const std::string& section, const std::vector<ConfigKeyInfo>& keys,
                const std::vector<std::string>& old_rows, std::ostringstream* out, std::vector<std::string>* problems) {
  std::map<std::string, std::string> meaning;
  for (const std::string& row : old_rows) {
    const std::vector<std::string> cells = Cells(row);
    if (cells.size() == 4 && cells[0] != "key" && cells[0].rfind("---", 0) != 0) meaning[cells[0]] = cells[3];
  }
  std::set<std::string> used;
  *out << kHeader;
  for (const ConfigKeyInfo& k : keys) {
    if (SectionOf(k.path) != section) continue;
    const std::string cell = KeyCell(k);
    const auto it = meaning.find(cell);
    if (it == meaning.end()) problems->push_back(section + ": no row for " + cell);
    used.insert(cell);
    *out << "| " << cell << " | " << DefaultCell(k) << " | " << RuleCell(k) << " | "
         << (it == meaning.end() ? "TODO" : it->second) << " |\n";
  }
  for (const auto& [cell, text] : meaning) {
    if (used.count(cell) == 0) problems->push_back(section + ": row " + cell + " names no key");
  }
}

}  // namespace

std::string UpdateConfigReference(const std::string& doc, std::vector<std::string>* problems) {
  const std::vector<ConfigKeyInfo> keys = ConfigKeys();
  std::set<std::string> sections;
  for (const std::string& s : ConfigSections()) sections.insert(s);
  std::set<std::string> seen;
  std::ostringstream out;
  std::istringstream in(doc);
  std::string line;
  while (std::getline(in, line)) {
    out << line << "\n";
    const std::string begin = kBegin;
    if (line.rfind(begin, 0) != 0 || line.size() < begin.size() + 4) continue;
    const std::string section = line.substr(begin.size(), line.size() - begin.size() - std::string(kBeginEnd).size());
    if (sections.count(section) == 0) problems->push_back("table of an unknown section: " + section);
    if (!seen.insert(section).second) problems->push_back("two tables of section " + section);
    std::vector<std::string> rows;
    bool closed = false;
    while (std::getline(in, line)) {
      if (line == kEnd) {
        closed = true;
        break;
      }
      rows.push_back(line);
    }
    if (!closed) problems->push_back("table of " + section + " has no end marker");
    WriteTable(section, keys, rows, &out, problems);
    out << kEnd << "\n";
  }
  for (const std::string& s : sections) {
    if (seen.count(s) == 0) problems->push_back("no table of section " + s);
  }
  return out.str();
}

}  // namespace ssrbias::io
