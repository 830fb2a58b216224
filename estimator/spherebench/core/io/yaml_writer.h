// The scalars of the YAML files SphereBench writes (vio.yaml, eval reports, scenario echoes), in
// the one form every writer uses: strings double-quoted with YAML's escapes, numbers shortest
// round-trip (number_text.h) with YAML's .nan and .inf for non-finite values. yaml_reader.h reads
// both back to the same string and the same double.
#pragma once

#include <string>
#include <string_view>

namespace sb {

// `s` as a YAML double-quoted string: '"' and '\' escaped, newline, tab and carriage return as
// \n, \t and \r, and the other control bytes (NUL included) as \xNN, so any byte string reads back
// unchanged; bytes from 0x80 up (UTF-8) are written as they are.
std::string yaml_quoted(std::string_view s);

// `v` as a YAML number: the shortest text that reads back as v; .nan, .inf and -.inf.
std::string yaml_number(double v);

}  // namespace sb
