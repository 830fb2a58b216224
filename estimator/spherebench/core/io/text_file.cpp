#include "spherebench/core/io/text_file.h"

#include <fstream>
#include <sstream>

#include "spherebench/core/common/error.h"

namespace sb {

void write_text_file(const std::filesystem::path& file, const std::string& text) {
  std::ofstream out(file, std::ios::binary);
  if (!out) throw InputError(file.string() + ": cannot open for writing");
  out << text;
  if (!out) throw InputError(file.string() + ": write error");
}

std::string read_text_file_or_empty(const std::filesystem::path& file) {
  std::ifstream in(file, std::ios::binary);
  if (!in) return {};
  std::ostringstream s;
  s << in.rdbuf();
  return s.str();
}

}  // namespace sb
