#include "sim/mj_scene.h"

#include <array>
#include <cstring>
#include <opencv2/imgcodecs.hpp>
#include <regex>
#include <set>
#include <vector>

#include "common/error.h"
#include "config/yaml_reader.h"
#include "sim/procedural_texture.h"

namespace sb::sim {
namespace {

// Adds `name` with `bytes` to the VFS; false on MuJoCo's refusal.
bool add_file(mjVFS* vfs, const std::string& name, const std::vector<uchar>& bytes) {
  if (mj_makeEmptyFileVFS(vfs, name.c_str(), static_cast<int>(bytes.size())) != 0) return false;
  const int i = mj_findFileVFS(vfs, name.c_str());
  std::memcpy(vfs->filedata[i], bytes.data(), bytes.size());
  return true;
}

MjScene load(const std::string& xml, const std::string& name, const std::string& source) {
  mjVFS vfs;
  mj_defaultVFS(&vfs);
  std::vector<uchar> xml_bytes(xml.begin(), xml.end());
  bool ok = add_file(&vfs, name, xml_bytes);
  // Procedural textures referenced by the model.
  const std::regex tex_re(R"(proc_(\d+)(?:_(\d+)_(\d+)_(\d+))?\.png)");
  std::set<std::string> done;
  for (auto it = std::sregex_iterator(xml.begin(), xml.end(), tex_re); ok && it != std::sregex_iterator(); ++it) {
    const std::smatch& m = *it;
    if (!done.insert(m.str(0)).second) continue;
    const std::uint64_t seed = std::stoull(m.str(1));
    cv::Vec3f tint(1.0f, 1.0f, 1.0f);
    if (m[2].matched) tint = cv::Vec3f(std::stof(m.str(4)) / 100.0f, std::stof(m.str(3)) / 100.0f, std::stof(m.str(2)) / 100.0f);
    std::vector<uchar> png;
    cv::imencode(".png", make_procedural_texture(512, seed, tint), png);
    ok = add_file(&vfs, m.str(0), png);
  }
  if (!ok) {
    mj_deleteVFS(&vfs);
    throw InputError(source + ": could not stage the model in MuJoCo's virtual file system");
  }
  std::array<char, 1024> error{};
  mjModel* model = mj_loadXML(name.c_str(), &vfs, error.data(), static_cast<int>(error.size()));
  mj_deleteVFS(&vfs);
  if (model == nullptr) throw InputError(source + ": MuJoCo could not load the model: " + error.data());
  mjData* data = mj_makeData(model);
  mj_forward(model, data);
  return {model, data};
}

}  // namespace

MjScene MjScene::from_file(const std::string& mjcf_path) {
  return load(read_text_file(mjcf_path), "scene.xml", mjcf_path);
}

MjScene MjScene::from_string(const std::string& mjcf, const std::string& name) {
  return load(mjcf, name, name);
}

}  // namespace sb::sim
