// ssrbias-config-reference DOC [--check]: rewrites the key tables of the
// configuration reference from the key tables of the parser
// (UpdateConfigReference); --check only says whether DOC is up to date.
// Exit 0: up to date (or rewritten), 1: out of date (--check) or a key
// without a meaning (listed on stderr; its row says TODO), 2: usage or I/O.
#include "ssrbias/io/config_keys.hpp"

#include <fstream>
#include <iostream>
#include <sstream>
#include <string>
#include <vector>

int main(int argc, char** argv) {
  const bool check = argc == 3 && std::string(argv[2]) == "--check";
  if (argc != 2 && !check) {
    std::cerr << "usage: ssrbias-config-reference DOC [--check]\n";
    return 2;
  }
  std::ifstream in(argv[1], std::ios::binary);
  if (!in) {
    std::cerr << argv[1] << ": cannot read\n";
    return 2;
  }
  std::ostringstream text;
  text << in.rdbuf();
  std::vector<std::string> problems;
  const std::string updated = ssrbias::io::UpdateConfigReference(text.str(), &problems);
  for (const std::string& p : problems) std::cerr << argv[1] << ": " << p << "\n";
  if (updated == text.str()) return problems.empty() ? 0 : 1;
  if (check) {
    std::cerr << argv[1] << ": out of date (cmake --build build --target config-reference)\n";
    return 1;
  }
  std::ofstream out(argv[1], std::ios::binary);
  out << updated;
  if (!out) {
    std::cerr << argv[1] << ": cannot write\n";
    return 2;
  }
  std::cerr << argv[1] << ": key tables rewritten\n";
  return problems.empty() ? 0 : 1;
}
