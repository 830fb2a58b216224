#include "spherebench/core/io/data_dirs.h"

#include <cstdlib>
#include <string>
#include <system_error>

#include "spherebench/core/common/error.h"

namespace sb {

DataDirs data_dirs_at(const std::filesystem::path& root) {
  std::error_code ec;
  if (!std::filesystem::is_directory(root / "rigs", ec)) {
    throw InputError(root.string() + ": not a SphereBench data folder (expected rigs/, models/ and "
                     "scenarios/ inside it)");
  }
  return DataDirs{root, root / "rigs", root / "models", root / "scenarios"};
}

DataDirs find_data_dirs() {
  if (const char* env = std::getenv("SPHEREBENCH_DATA_DIR"); env != nullptr && *env != '\0') {
    return data_dirs_at(std::filesystem::path(env));
  }
  std::error_code ec;
  const std::filesystem::path exe = std::filesystem::read_symlink("/proc/self/exe", ec);
  if (ec) {
    throw InputError("cannot locate the running program (/proc/self/exe: " + ec.message() +
                     "); set SPHEREBENCH_DATA_DIR to the share/spherebench folder");
  }
  const std::filesystem::path root = exe.parent_path().parent_path() / "share" / "spherebench";
  if (!std::filesystem::is_directory(root / "rigs", ec)) {
    throw InputError(root.string() + ": SphereBench's data folder not found beside the program " +
                     exe.string() + " (expected share/spherebench/rigs there); set " +
                     "SPHEREBENCH_DATA_DIR to the share/spherebench folder");
  }
  return data_dirs_at(root);
}

}  // namespace sb
