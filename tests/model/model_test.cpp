// Model::Builder checks and the Model accessors.

#include "agp/model/model.hpp"

#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include <numbers>

#include "agp/core/error.hpp"

namespace agp {
namespace {

using ::testing::HasSubstr;

Joint revolute(const std::string& name, double lo, double hi, const Vec3& axis = Vec3::UnitZ()) {
  Joint j;
  j.name = name;
  j.type = JointType::kRevolute;
  j.axis = axis;
  j.lower = lo;
  j.upper = hi;
  return j;
}

std::string error_of(const std::function<void()>& f) {
  try {
    f();
  } catch (const Error& e) {
    return e.what();
  }
  return "";
}

TEST(Model, BuildAndFind) {
  Model::Builder b("m", "file.urdf");
  b.add_root("base");
  const int a = b.add_link("a", 0, revolute("ja", 0.5, 1.0, Vec3(0, 0, 3)));
  Joint ball;
  ball.name = "jb";
  ball.type = JointType::kBall;
  ball.merged_from = {"jb_x", "jb_y", "jb_z"};
  ball.merged_axes = {Vec3::UnitX(), Vec3::UnitY(), Vec3::UnitZ()};
  const int c = b.add_link("c", a, ball);
  const Model m = std::move(b).finalize();
  EXPECT_EQ(m.source(), "file.urdf");
  EXPECT_EQ(m.num_links(), 3);
  EXPECT_EQ(m.nq(), 5);
  EXPECT_EQ(m.nv(), 4);
  EXPECT_EQ(m.num_moving_joints(), 2);
  EXPECT_EQ(m.joint(a).q_index, 0);
  EXPECT_EQ(m.joint(c).q_index, 1);
  EXPECT_TRUE(m.joint(a).axis.isApprox(Vec3::UnitZ()));  // normalised
  EXPECT_EQ(m.find_link("c"), c);
  EXPECT_EQ(m.find_joint("jb"), c);
  EXPECT_EQ(m.find_joint("jb_y"), c);  // merged names resolve to the ball
  EXPECT_FALSE(m.find_joint("nope"));
  EXPECT_FALSE(m.find_link("nope"));
  EXPECT_EQ(m.link(0).children, std::vector<int>{a});
  const VecX q0 = m.neutral();
  EXPECT_DOUBLE_EQ(q0[0], 0.5);  // 0 clamped into [0.5, 1]
  EXPECT_DOUBLE_EQ(q0[1], 1.0);  // identity quaternion w
  EXPECT_DOUBLE_EQ(q0.tail(3).norm(), 0.0);
}

TEST(Model, BuilderRejects) {
  EXPECT_THAT(error_of([] {
                Model::Builder b("m");
                b.add_root("base");
                b.add_link("a", 0, revolute("j", 2, 1));
              }),
              HasSubstr("joint 'j': lower limit 2 > upper limit 1"));
  EXPECT_THAT(error_of([] {
                Model::Builder b("m");
                b.add_root("base");
                b.add_link("a", 0, revolute("j", -1, 1, Vec3::Zero()));
              }),
              HasSubstr("joint 'j': axis is zero"));
  EXPECT_THAT(error_of([] {
                Model::Builder b("m");
                b.add_root("base");
                b.add_link("a", 0, revolute("j", -1, std::numeric_limits<double>::quiet_NaN()));
              }),
              HasSubstr("limits must be finite"));
  EXPECT_THAT(error_of([] {
                Model::Builder b("m");
                b.add_link("a", 0, revolute("j", -1, 1));
              }),
              HasSubstr("add the root link before link 'a'"));
  EXPECT_THAT(error_of([] {
                Model::Builder b("m");
                b.add_root("base");
                b.add_link("a", 5, revolute("j", -1, 1));
              }),
              HasSubstr("parent link index 5"));
  EXPECT_THAT(error_of([] {
                Model::Builder b("m");
                b.add_root("base");
                b.add_link("a", 0, revolute("j", -1, 1));
                b.add_link("a", 1, revolute("k", -1, 1));
                std::move(b).finalize();
              }),
              HasSubstr("link name 'a' used twice"));
  EXPECT_THAT(error_of([] {
                Model::Builder b("m");
                b.add_root("base");
                b.add_link("a", 0, revolute("j", -1, 1));
                b.add_link("b", 1, revolute("j", -1, 1));
                std::move(b).finalize();
              }),
              HasSubstr("joint name 'j' used twice"));
  EXPECT_THAT(error_of([] {
                Model::Builder b("m");
                b.add_root("base");
                Joint j = revolute("j", -1, 1);
                j.X_PJ.linear() *= 2.0;  // not a rotation
                b.add_link("a", 0, j);
              }),
              HasSubstr("joint 'j': origin must be a finite rigid transform"));
  EXPECT_THAT(error_of([] {
                Model::Builder b("m");
                b.add_root("base");
                Geometry g;
                g.type = GeometryType::kBox;
                g.size = Vec3(1, -1, 1);
                b.add_geometry(0, g);
              }),
              HasSubstr("link 'base': box size must be positive"));
  EXPECT_THAT(error_of([] {
                Model::Builder b("m");
                b.add_root("base");
                Geometry g;
                g.type = GeometryType::kCylinder;
                g.radius = 0.1;
                g.length = 0.0;
                b.add_geometry(0, g);
              }),
              HasSubstr("cylinder length must be positive"));
  EXPECT_THAT(error_of([] {
                Model::Builder b("m");
                b.add_root("base");
                Joint j;
                j.name = "ball";
                j.type = JointType::kBall;
                j.ball.twist_lower = 1.0;
                j.ball.twist_upper = 0.0;
                b.add_link("a", 0, j);
              }),
              HasSubstr("ball joint 'ball': twist lower limit 1 > upper limit 0"));
  EXPECT_THAT(error_of([] {
                Model::Builder b("m");
                b.add_root("base");
                Joint j;
                j.name = "ball";
                j.type = JointType::kBall;
                j.ball.swing_axis1 = Vec3::UnitZ();  // same as the twist axis
                b.add_link("a", 0, j);
              }),
              HasSubstr("must be orthogonal"));
}

TEST(Model, CapsuleOfZeroLengthIsASphere) {
  Model::Builder b("m");
  b.add_root("base");
  Geometry g;
  g.type = GeometryType::kCapsule;
  g.radius = 0.1;
  g.length = 0.0;
  EXPECT_NO_THROW(b.add_geometry(0, g));
}

TEST(Model, WithBasePoseRejectsNonRigid) {
  Model::Builder b("m");
  b.add_root("base");
  const Model m = std::move(b).finalize();
  Iso3 X = Iso3::Identity();
  X.linear()(0, 0) = 3.0;
  EXPECT_THROW(m.with_base_pose(X), Error);
}

}  // namespace
}  // namespace agp
