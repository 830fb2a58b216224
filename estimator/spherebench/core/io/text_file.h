// Whole text files: written at once (an InputError naming the file when it cannot be opened or
// written), or read back as they are, empty when absent (for records compared byte for byte,
// such as a study cell's inputs and status).
#pragma once

#include <filesystem>
#include <string>

namespace sb {

void write_text_file(const std::filesystem::path& file, const std::string& text);

// The file's bytes; empty when it does not exist or cannot be read.
std::string read_text_file_or_empty(const std::filesystem::path& file);

}  // namespace sb
