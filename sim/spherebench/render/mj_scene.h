// A MuJoCo model and its data, loaded from an MJCF file or string. Textures named "proc_<seed>.png"
// (optionally "proc_<seed>_<r>_<g>_<b>.png" with a tint in percent) are generated procedurally
// and served to MuJoCo from memory, so scenes need no image files. MuJoCo's own names stay inside
// sim/: everything else sees poses and images.
// The rig is a mocap body named "spherebench_rig" (kinematic: no physics stepping). A scene may
// declare it itself, e.g. with visual geoms for other viewers; otherwise an empty one is added at
// the start of the first <worldbody>. Geoms in group kRigGeomGroup (3) are the rig's own: they
// are hidden from the rig's cameras and ignored by the landmark rays.
#pragma once

#include <memory>
#include <string>

#include <mujoco/mujoco.h>

#include "spherebench/core/common/types.h"

namespace sb::sim {

struct MjModelDeleter {
  void operator()(mjModel* m) const { mj_deleteModel(m); }
};
struct MjDataDeleter {
  void operator()(mjData* d) const { mj_deleteData(d); }
};

class MjScene {
 public:
  static constexpr const char* kRigBodyName = "spherebench_rig";
  static constexpr int kRigGeomGroup = 3;

  // Throws InputError naming the file and MuJoCo's message when the model does not load.
  static MjScene from_file(const std::string& mjcf_path);
  static MjScene from_string(const std::string& mjcf, const std::string& name = "scene.xml");

  mjModel* model() const { return model_.get(); }
  mjData* data() const { return data_.get(); }

  // Moves the rig's mocap body to T_world_body and updates the kinematics (mj_kinematics);
  // rig_pose() reads the body's pose back from MuJoCo.
  void set_rig_pose(const Transform& T_world_body);
  Transform rig_pose() const;

  // The distance along the unit direction `dir` from `from` to the first scene geom hit (the rig's
  // own geoms, group kRigGeomGroup, are not scene), or −1 when the ray hits nothing; `geom` gets
  // the geom's id (−1: none). `data`: this scene's state or a copy_data() of it.
  double cast_ray(const mjData* data, const Vec3& from, const Vec3& dir, int* geom = nullptr) const;

  // An independent mjData of the same model at the same state (for casting rays on another
  // thread while this one moves the rig).
  std::unique_ptr<mjData, MjDataDeleter> copy_data() const;

  // Takes ownership of both.
  MjScene(mjModel* m, mjData* d);

 private:
  int rig_body_ = -1, rig_mocap_ = -1;
  std::unique_ptr<mjModel, MjModelDeleter> model_;
  std::unique_ptr<mjData, MjDataDeleter> data_;
};

}  // namespace sb::sim
