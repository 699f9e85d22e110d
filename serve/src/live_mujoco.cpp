// The full robot behind LiveSimulation: ClosedLoop over MujocoPlant, and the model's geoms
// (types, sizes, colours; poses every cycle) for the page.
#include <mujoco/mujoco.h>

#include "cpwalk/mujoco/mujoco_plant.hpp"
#include "cpwalk/serve/closed_loop_live.hpp"
#include "cpwalk/serve/live_adapters.hpp"

namespace cpwalk::serve {

namespace {

const char* geom_type_name(int t) {
  switch (t) {
    case mjGEOM_BOX:
      return "box";
    case mjGEOM_SPHERE:
      return "sphere";
    case mjGEOM_CAPSULE:
      return "capsule";
    case mjGEOM_CYLINDER:
      return "cylinder";
    case mjGEOM_ELLIPSOID:
      return "ellipsoid";
    default:
      return nullptr;  // planes (the floor is drawn by the page), meshes, height fields
  }
}

// The geoms the page draws: every primitive of a body other than the world, visible.
std::vector<int> drawn_geoms(const mjModel* m) {
  std::vector<int> ids;
  for (int g = 0; g < m->ngeom; ++g)
    if (m->geom_bodyid[g] > 0 && geom_type_name(m->geom_type[g]) && m->geom_rgba[4 * g + 3] > 0)
      ids.push_back(g);
  return ids;
}

}  // namespace

std::unique_ptr<LiveSimulation> make_mujoco_live(const Scenario& scenario) {
  auto plant = std::make_unique<mujoco::MujocoPlant>(scenario, mujoco::MujocoRunOptions{});
  const mujoco::MujocoPlant* p = plant.get();  // owned by the loop, alive as long as it
  const std::vector<int> ids = drawn_geoms(p->model());
  GeomHook hook;
  hook.describe = [p, ids](std::vector<GeomInfo>& geoms) {
    const mjModel* m = p->model();
    for (int g : ids)
      geoms.push_back(
          GeomInfo{geom_type_name(m->geom_type[g]),
                   {m->geom_size[3 * g], m->geom_size[3 * g + 1], m->geom_size[3 * g + 2]},
                   {m->geom_rgba[4 * g], m->geom_rgba[4 * g + 1], m->geom_rgba[4 * g + 2],
                    m->geom_rgba[4 * g + 3]}});
  };
  hook.poses = [p, ids](std::vector<double>& out) {
    const mjData* d = p->data();
    std::size_t k = 0;
    for (int g : ids) {
      if (k + 7 > out.size()) return;
      mjtNum q[4];
      mju_mat2Quat(q, d->geom_xmat + 9 * g);
      for (int i = 0; i < 3; ++i) out[k++] = d->geom_xpos[3 * g + i];
      for (int i = 0; i < 4; ++i) out[k++] = q[i];
    }
  };
  return make_closed_loop_live(scenario, std::move(plant), std::move(hook));
}

}  // namespace cpwalk::serve
