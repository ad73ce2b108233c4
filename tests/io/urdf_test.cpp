// URDF loading: the real models load with the expected structure, the collision geometry agrees
// with urdfdom's own reading, and every malformed case of issue item 2 is rejected with a message
// naming the file and the element.

#include "agp/io/urdf.hpp"

#include <gmock/gmock.h>
#include <gtest/gtest.h>
#include <urdf_parser/urdf_parser.h>

#include <fstream>
#include <string>

#include "agp/core/error.hpp"

namespace agp {
namespace {

using ::testing::HasSubstr;

const std::string kHuman =
    std::string(AGP_SOURCE_DIR) + "/data/human_gazebo/humanSubject01_48dof.urdf";
const std::string kPanda = std::string(AGP_SOURCE_DIR) + "/data/panda/panda_spherized.urdf";

std::string write_temp(const std::string& name, const std::string& text) {
  const std::string path = ::testing::TempDir() + "/agp_urdf_test_" + name + ".urdf";
  std::ofstream(path) << text;
  return path;
}

// A small valid robot; the malformed cases below edit one element of it.
std::string robot(const std::string& joint1_extra = "",
                  const std::string& geometry = "<box size=\"0.1 0.2 0.3\"/>",
                  const std::string& more = "", const std::string& axis = "0 0 1",
                  const std::string& limits = "lower=\"-1\" upper=\"1\"") {
  return "<?xml version=\"1.0\"?>\n"
         "<robot name=\"r\">\n"
         "  <link name=\"base\"/>\n"
         "  <link name=\"a\">\n"
         "    <collision><origin xyz=\"0 0 0.1\"/><geometry>" +
         geometry +
         "</geometry></collision>\n"
         "  </link>\n"
         "  <link name=\"b\"/>\n"
         "  <joint name=\"j1\" type=\"revolute\">\n"
         "    <parent link=\"base\"/><child link=\"a\"/>\n"
         "    <origin xyz=\"0 0 1\" rpy=\"0 0 0\"/>\n"
         "    <axis xyz=\"" +
         axis +
         "\"/>\n"
         "    <limit " +
         limits + " effort=\"1\" velocity=\"2\"/>\n" + joint1_extra +
         "  </joint>\n"
         "  <joint name=\"j2\" type=\"prismatic\">\n"
         "    <parent link=\"a\"/><child link=\"b\"/>\n"
         "    <axis xyz=\"1 0 0\"/>\n"
         "    <limit lower=\"0\" upper=\"0.5\" effort=\"1\" velocity=\"1\"/>\n"
         "  </joint>\n" +
         more + "</robot>\n";
}

// Loads `text` from a file and returns the error message ("" if it loaded).
std::string load_error(const std::string& name, const std::string& text) {
  const std::string path = write_temp(name, text);
  try {
    load_urdf(path);
  } catch (const Error& e) {
    return e.what();
  }
  return "";
}

TEST(Urdf, SmallRobotLoads) {
  const Model m = load_urdf(write_temp("ok", robot()));
  EXPECT_EQ(m.name(), "r");
  ASSERT_EQ(m.num_links(), 3);
  EXPECT_EQ(m.link(0).name, "base");
  EXPECT_EQ(m.link(1).name, "a");
  EXPECT_EQ(m.joint(1).name, "j1");
  EXPECT_EQ(m.joint(1).type, JointType::kRevolute);
  EXPECT_EQ(m.joint(2).type, JointType::kPrismatic);
  EXPECT_DOUBLE_EQ(m.joint(1).lower, -1.0);
  EXPECT_DOUBLE_EQ(m.joint(1).upper, 1.0);
  EXPECT_DOUBLE_EQ(m.joint(1).velocity_limit, 2.0);
  EXPECT_EQ(m.nq(), 2);
  ASSERT_EQ(m.link(1).collision.size(), 1u);
  EXPECT_EQ(m.link(1).collision[0].type, GeometryType::kBox);
  EXPECT_TRUE(m.link(1).collision[0].size.isApprox(Vec3(0.1, 0.2, 0.3)));
  EXPECT_TRUE(m.link(1).collision[0].X_LG.translation().isApprox(Vec3(0, 0, 0.1)));
}

TEST(Urdf, AxisIsNormalised) {
  const Model m = load_urdf(write_temp("axis2", robot("", "<box size=\"1 1 1\"/>", "", "0 0 2")));
  EXPECT_TRUE(m.joint(1).axis.isApprox(Vec3::UnitZ()));
}

TEST(Urdf, CapsuleIsSupported) {
  const Model m =
      load_urdf(write_temp("capsule", robot("", "<capsule radius=\"0.05\" length=\"0.3\"/>")));
  ASSERT_EQ(m.link(1).collision.size(), 1u);
  EXPECT_EQ(m.link(1).collision[0].type, GeometryType::kCapsule);
  EXPECT_DOUBLE_EQ(m.link(1).collision[0].radius, 0.05);
  EXPECT_DOUBLE_EQ(m.link(1).collision[0].length, 0.3);
}

TEST(Urdf, ContinuousJointHasInfiniteLimits) {
  std::string text = robot();
  text.replace(text.find("type=\"revolute\""), 15, "type=\"continuous\"");
  const Model m = load_urdf(write_temp("continuous", text));
  EXPECT_EQ(m.joint(1).type, JointType::kContinuous);
  EXPECT_TRUE(std::isinf(m.joint(1).lower) && m.joint(1).lower < 0);
  EXPECT_TRUE(std::isinf(m.joint(1).upper) && m.joint(1).upper > 0);
}

TEST(Urdf, BasePoseApplied) {
  UrdfOptions o;
  o.base_pose = Iso3(Eigen::Translation3d(1, 2, 3));
  const Model m = load_urdf(write_temp("base", robot()), o);
  EXPECT_TRUE(base_pose(m).translation().isApprox(Vec3(1, 2, 3)));
}

// ---------------------------------------------------------------- malformed models

struct Malformed {
  const char* name;
  std::string text;
  std::vector<std::string> expected;  // substrings of the message
};

class UrdfMalformed : public ::testing::TestWithParam<Malformed> {};

TEST_P(UrdfMalformed, RejectedNamingFileAndElement) {
  const Malformed& c = GetParam();
  const std::string msg = load_error(c.name, c.text);
  ASSERT_FALSE(msg.empty()) << c.name << " was accepted";
  EXPECT_THAT(msg, HasSubstr(std::string("agp_urdf_test_") + c.name + ".urdf")) << msg;
  for (const auto& s : c.expected) EXPECT_THAT(msg, HasSubstr(s));
}

const std::string kBox = "<box size=\"1 1 1\"/>";

INSTANTIATE_TEST_SUITE_P(
    Cases, UrdfMalformed,
    ::testing::Values(
        Malformed{"cycle",
                  robot("", kBox,
                        "<joint name=\"j3\" type=\"fixed\"><parent link=\"b\"/><child "
                        "link=\"base\"/></joint>\n"),
                  {"joint cycle", "'j3'", "'j1'", "'j2'"}},
        Malformed{"two_parents",
                  robot("", kBox,
                        "<link name=\"c\"/>\n"
                        "<joint name=\"j3\" type=\"fixed\"><parent link=\"c\"/><child "
                        "link=\"b\"/></joint>\n"),
                  {"joint 'j3'", "link 'b' has two parents", "'j2'"}},
        Malformed{"lower_upper",
                  robot("", kBox, "", "0 0 1", "lower=\"2\" upper=\"1\""),
                  {":12: joint 'j1': lower limit 2 > upper limit 1"}},
        Malformed{"zero_axis", robot("", kBox, "", "0 0 0"), {"joint 'j1'", "axis is zero"}},
        Malformed{"negative_box",
                  robot("", "<box size=\"0.1 -0.2 0.3\"/>"),
                  {"link 'a'", "box size must be positive"}},
        Malformed{"zero_sphere",
                  robot("", "<sphere radius=\"0\"/>"),
                  {"link 'a'", "sphere radius must be positive"}},
        Malformed{"negative_cylinder",
                  robot("", "<cylinder radius=\"0.1\" length=\"-1\"/>"),
                  {"link 'a'", "cylinder length must be positive"}},
        Malformed{"nan_limit",
                  robot("", kBox, "", "0 0 1", "lower=\"nan\" upper=\"1\""),
                  {"joint 'j1'", "lower", "not a finite number: 'nan'"}},
        Malformed{"inf_origin",
                  [] {
                    std::string text = robot();
                    text.replace(text.find("xyz=\"0 0 1\""), 11, "xyz=\"0 inf 1\"");
                    return text;
                  }(),
                  {"joint 'j1'", "xyz", "not three finite numbers"}},
        Malformed{"nan_radius",
                  robot("", "<sphere radius=\"NaN\"/>"),
                  {"link 'a'", "radius", "not a finite number"}},
        Malformed{"unknown_parent",
                  robot("", kBox,
                        "<joint name=\"j3\" type=\"fixed\"><parent link=\"nowhere\"/><child "
                        "link=\"b\"/></joint>\n"),
                  {"joint 'j3'", "parent link 'nowhere' is not defined"}},
        Malformed{"unknown_child",
                  robot("", kBox,
                        "<joint name=\"j3\" type=\"fixed\"><parent link=\"b\"/><child "
                        "link=\"ghost\"/></joint>\n"),
                  {"joint 'j3'", "child link 'ghost' is not defined"}},
        Malformed{"several_roots",
                  robot("", kBox, "<link name=\"orphan\"/>\n"),
                  {"several roots", "'base'", "'orphan'"}},
        Malformed{"mesh",
                  robot("", "<mesh filename=\"a.stl\"/>"),
                  {"link 'a'", "collision mesh geometry is not supported"}},
        Malformed{
            "duplicate_link", robot("", kBox, "<link name=\"a\"/>\n"), {"link 'a' defined twice"}},
        Malformed{"duplicate_joint",
                  robot("", kBox,
                        "<link name=\"c\"/><joint name=\"j1\" type=\"fixed\"><parent "
                        "link=\"b\"/><child link=\"c\"/></joint>\n"),
                  {"joint 'j1' defined twice"}},
        Malformed{"missing_limit",
                  [] {
                    std::string text = robot();
                    const auto p = text.find("<limit");
                    text.erase(p, text.find("/>", p) + 2 - p);
                    return text;
                  }(),
                  {"joint 'j1'", "needs a <limit>"}},
        Malformed{"unknown_type",
                  [] {
                    std::string text = robot();
                    text.replace(text.find("type=\"revolute\""), 15, "type=\"hinge\"");
                    return text;
                  }(),
                  {"joint 'j1'", "unknown joint type 'hinge'"}},
        Malformed{"floating",
                  [] {
                    std::string text = robot();
                    text.replace(text.find("type=\"revolute\""), 15, "type=\"floating\"");
                    return text;
                  }(),
                  {"joint 'j1'", "floating joints are not supported"}},
        Malformed{"repeated_attribute",
                  robot("", kBox, "", "0 0 1", "lower=\"-1\" upper=\"1\" velocity=\"-3\""),
                  {"malformed XML", "attribute 'velocity' repeated"}},
        Malformed{"bad_xml",
                  "<robot name=\"r\"><link name=\"a\"></robot>",
                  {":1: malformed XML", "closes <link>"}},
        Malformed{"not_robot", "<model name=\"r\"/>", {"expected <robot>"}},
        Malformed{"no_links", "<robot name=\"r\"/>", {"has no <link>"}},
        Malformed{"self_parent",
                  robot("", kBox,
                        "<link name=\"c\"/><joint name=\"j3\" type=\"fixed\"><parent "
                        "link=\"c\"/><child link=\"c\"/></joint>\n"),
                  {"joint 'j3'", "its own parent"}},
        Malformed{"geometry_empty", robot("", ""), {"link 'a'", "exactly one shape"}}),
    [](const ::testing::TestParamInfo<Malformed>& case_info) {
      return std::string(case_info.param.name);
    });

TEST(Urdf, NegativeVelocityRejected) {
  std::string t = robot();
  t.replace(t.find("velocity=\"2\""), 12, "velocity=\"-2\"");
  const std::string msg = load_error("neg_vel", t);
  EXPECT_THAT(msg, HasSubstr("joint 'j1'"));
  EXPECT_THAT(msg, HasSubstr("velocity limit must be >= 0"));
}

TEST(Urdf, MissingFileNamed) {
  try {
    load_urdf("/nonexistent/robot.urdf");
    FAIL();
  } catch (const Error& e) {
    EXPECT_THAT(e.what(), HasSubstr("/nonexistent/robot.urdf"));
  }
}

// ---------------------------------------------------------------- real models

TEST(Urdf, HumanRevoluteForm) {
  const Model m = load_urdf(kHuman);
  EXPECT_EQ(m.num_links(), 51);  // every link of the file
  EXPECT_EQ(m.nq(), 48);
  EXPECT_EQ(m.num_moving_joints(), 48);
  EXPECT_EQ(m.link(0).name, "Pelvis");
  for (int k = 1; k < m.num_links(); ++k) EXPECT_LT(m.parent_link(k), k);
  ASSERT_TRUE(m.find_link("RightHand"));
  ASSERT_TRUE(m.find_joint("jRightShoulder_roty"));
  EXPECT_EQ(m.joint(*m.find_joint("jRightHandCOM")).type, JointType::kFixed);
}

TEST(Urdf, HumanBallForm) {
  UrdfOptions o;
  o.merge_ball_joints = true;
  const Model m = load_urdf(kHuman, o);
  const Model rev = load_urdf(kHuman);
  int balls = 0;
  for (const Joint& j : m.joints()) balls += j.type == JointType::kBall ? 1 : 0;
  // T9T8, T1C7, both shoulders, both hips, both ankles.
  EXPECT_EQ(balls, 8);
  EXPECT_EQ(m.num_links(), rev.num_links() - 2 * 8);
  EXPECT_EQ(m.nq(), 48 - 8 * 3 + 8 * 4);
  EXPECT_EQ(m.nv(), 48);
  const auto k = m.find_joint("jRightShoulder_rotz");
  ASSERT_TRUE(k);
  const Joint& s = m.joint(*k);
  EXPECT_EQ(s.type, JointType::kBall);
  EXPECT_EQ(s.name, "jRightShoulder");
  EXPECT_EQ(m.link(*k).name, "RightUpperArm");
  EXPECT_EQ(m.link(s.parent_link).name, "RightShoulder");
  ASSERT_EQ(s.merged_from.size(), 3u);
  EXPECT_EQ(s.merged_from[0], "jRightShoulder_rotx");
  EXPECT_EQ(s.merged_from[2], "jRightShoulder_rotz");
  // The upper arm bone runs along -y (elbow origin (0, -0.27, 0)): twist about roty.
  EXPECT_TRUE(s.ball.twist_axis.isApprox(Vec3::UnitY()));
  EXPECT_TRUE(s.ball.swing_axis1.isApprox(Vec3::UnitX()));
  EXPECT_TRUE(s.ball.swing_axis2.isApprox(Vec3::UnitZ()));
  EXPECT_DOUBLE_EQ(s.ball.twist_lower, -1.5708);
  EXPECT_DOUBLE_EQ(s.ball.swing1_lower, -2.35619);
  EXPECT_DOUBLE_EQ(s.ball.swing2_upper, 3.14159);
  EXPECT_TRUE(s.X_PJ.translation().isApprox(Vec3(0, -0.13047, 0)));
  EXPECT_FALSE(m.find_link("RightUpperArm_f1"));
  // 2-DoF joints stay revolute.
  EXPECT_EQ(m.joint(*m.find_joint("jRightElbow_roty")).type, JointType::kRevolute);
  // The neck's bone runs along z: twist about rotz.
  const Joint& neck = m.joint(*m.find_joint("jT1C7_rotx"));
  EXPECT_TRUE(neck.ball.twist_axis.isApprox(Vec3::UnitZ()));
  // Hip to knee along -z: twist about z; the foot's toe joint lies forward: twist about x.
  EXPECT_TRUE(m.joint(*m.find_joint("jRightHip_rotx")).ball.twist_axis.isApprox(Vec3::UnitZ()));
  EXPECT_TRUE(m.joint(*m.find_joint("jLeftAnkle_rotz")).ball.twist_axis.isApprox(Vec3::UnitX()));
  // The spine ball's child T8 has three child joints (neck, both shoulders): their mean is +z.
  EXPECT_TRUE(m.joint(*m.find_joint("jT9T8_roty")).ball.twist_axis.isApprox(Vec3::UnitZ()));
}

TEST(Urdf, Panda) {
  const Model m = load_urdf(kPanda);
  EXPECT_EQ(m.name(), "panda");
  EXPECT_EQ(m.nq(), 7);
  EXPECT_EQ(m.link(0).name, "panda_link0");
  int spheres = 0;
  for (const Link& l : m.links())
    for (const Geometry& g : l.collision) spheres += g.type == GeometryType::kSphere ? 1 : 0;
  EXPECT_EQ(spheres, 59);
  EXPECT_DOUBLE_EQ(m.joint(*m.find_joint("panda_joint4")).upper, 0.0873);
}

// Collision geometry is read by our own pass; urdfdom's reading of the same elements is the
// oracle for pose and size.
void expect_geometry_matches_urdfdom(const std::string& path) {
  const Model m = load_urdf(path);
  const auto um = urdf::parseURDFFile(path);
  ASSERT_TRUE(um);
  int compared = 0;
  for (const Link& l : m.links()) {
    const auto ul = um->getLink(l.name);
    ASSERT_TRUE(ul) << l.name;
    ASSERT_EQ(l.collision.size(), ul->collision_array.size()) << l.name;
    for (std::size_t i = 0; i < l.collision.size(); ++i) {
      const Geometry& g = l.collision[i];
      const urdf::Collision& uc = *ul->collision_array[i];
      const auto& p = uc.origin.position;
      const auto& r = uc.origin.rotation;
      EXPECT_TRUE(g.X_LG.translation().isApprox(Vec3(p.x, p.y, p.z), 1e-12) ||
                  Vec3(p.x, p.y, p.z).norm() < 1e-12);
      const Mat3 R = Quat(r.w, r.x, r.y, r.z).toRotationMatrix();
      EXPECT_LT((g.X_LG.linear() - R).norm(), 1e-9) << l.name;
      switch (uc.geometry->type) {
        case urdf::Geometry::BOX: {
          const auto& b = dynamic_cast<const urdf::Box&>(*uc.geometry);
          EXPECT_EQ(g.type, GeometryType::kBox);
          EXPECT_TRUE(g.size.isApprox(Vec3(b.dim.x, b.dim.y, b.dim.z)));
          break;
        }
        case urdf::Geometry::SPHERE:
          EXPECT_EQ(g.type, GeometryType::kSphere);
          EXPECT_DOUBLE_EQ(g.radius, dynamic_cast<const urdf::Sphere&>(*uc.geometry).radius);
          break;
        case urdf::Geometry::CYLINDER: {
          const auto& c = dynamic_cast<const urdf::Cylinder&>(*uc.geometry);
          EXPECT_EQ(g.type, GeometryType::kCylinder);
          EXPECT_DOUBLE_EQ(g.radius, c.radius);
          EXPECT_DOUBLE_EQ(g.length, c.length);
          break;
        }
        default:
          ADD_FAILURE() << "unexpected geometry in " << l.name;
      }
      ++compared;
    }
  }
  EXPECT_GT(compared, 10);
}

TEST(Urdf, HumanGeometryMatchesUrdfdom) {
  expect_geometry_matches_urdfdom(kHuman);
}
TEST(Urdf, PandaGeometryMatchesUrdfdom) {
  expect_geometry_matches_urdfdom(kPanda);
}

}  // namespace
}  // namespace agp
