#pragma once
// The shipped iCub-like model loaded at its walk_ready keyframe, for the tests that read the
// simulator's raw data (sensors, contacts) without a closed loop.

#include <mujoco/mujoco.h>

#include <gtest/gtest.h>

#include <memory>
#include <string>

namespace cpwalk::mujoco::testing {

struct ModelDeleter {
  void operator()(mjModel* m) const { mj_deleteModel(m); }
};
struct DataDeleter {
  void operator()(mjData* d) const { mj_deleteData(d); }
};
using ModelPtr = std::unique_ptr<mjModel, ModelDeleter>;  ///< owns an mjModel
using DataPtr = std::unique_ptr<mjData, DataDeleter>;     ///< owns an mjData

/// @brief Loads models/icub_like/icub_like.xml, resets to walk_ready and runs mj_forward.
class ShippedModelTest : public ::testing::Test {
 protected:
  void SetUp() override {
    const std::string xml = std::string(CPWALK_SOURCE_DIR) + "/models/icub_like/icub_like.xml";
    char err[1000] = "";
    model_.reset(mj_loadXML(xml.c_str(), nullptr, err, sizeof err));
    ASSERT_NE(model_, nullptr) << err;
    m = model_.get();
    data_.reset(mj_makeData(m));
    d = data_.get();
    mj_resetDataKeyframe(m, d, mj_name2id(m, mjOBJ_KEY, "walk_ready"));
    mj_forward(m, d);
  }
  std::unique_ptr<mjModel, ModelDeleter> model_;
  std::unique_ptr<mjData, DataDeleter> data_;
  mjModel* m = nullptr;
  mjData* d = nullptr;
};

}  // namespace cpwalk::mujoco::testing
