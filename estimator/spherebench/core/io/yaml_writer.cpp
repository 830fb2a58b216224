#include "spherebench/core/io/yaml_writer.h"

#include <cmath>

#include "spherebench/core/io/number_text.h"

namespace sb {

std::string yaml_quoted(std::string_view s) {
  std::string out = "\"";
  out.reserve(s.size() + 2);
  for (const char c : s) {
    switch (c) {
      case '"': out += "\\\""; break;
      case '\\': out += "\\\\"; break;
      case '\n': out += "\\n"; break;
      case '\t': out += "\\t"; break;
      case '\r': out += "\\r"; break;
      default:
        // Other control bytes (NUL included) as \xNN, which a YAML reader turns back into the same
        // byte; bytes from 0x80 up are left alone, so UTF-8 text stays readable.
        if (static_cast<unsigned char>(c) < 0x20 || c == '\x7f') {
          static constexpr char kHex[] = "0123456789abcdef";
          const auto byte = static_cast<unsigned char>(c);
          out += "\\x";
          out += kHex[byte >> 4];
          out += kHex[byte & 0xf];
        } else {
          out += c;
        }
    }
  }
  return out + "\"";
}

std::string yaml_number(double v) {
  if (std::isnan(v)) return ".nan";
  if (std::isinf(v)) return v > 0 ? ".inf" : "-.inf";
  return format_shortest(v);
}

}  // namespace sb
