// A MuJoCo model and its data, loaded from an MJCF file or string. Textures named "proc_<seed>.png"
// (optionally "proc_<seed>_<r>_<g>_<b>.png" with a tint in percent) are generated procedurally
// and served to MuJoCo from memory, so scenes need no image files. MuJoCo's own names stay inside
// sim/: everything else sees poses and images.
#pragma once

#include <memory>
#include <string>

#include <mujoco/mujoco.h>

namespace sb::sim {

struct MjModelDeleter {
  void operator()(mjModel* m) const { mj_deleteModel(m); }
};
struct MjDataDeleter {
  void operator()(mjData* d) const { mj_deleteData(d); }
};

class MjScene {
 public:
  // Throws InputError naming the file and MuJoCo's message when the model does not load.
  static MjScene from_file(const std::string& mjcf_path);
  static MjScene from_string(const std::string& mjcf, const std::string& name = "scene.xml");

  mjModel* model() const { return model_.get(); }
  mjData* data() const { return data_.get(); }

  // Takes ownership of both.
  MjScene(mjModel* m, mjData* d) : model_(m), data_(d) {}

 private:
  std::unique_ptr<mjModel, MjModelDeleter> model_;
  std::unique_ptr<mjData, MjDataDeleter> data_;
};

}  // namespace sb::sim
