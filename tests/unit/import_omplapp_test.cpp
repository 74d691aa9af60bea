// The OMPL.app importer on COLLADA files written by the test: Z_UP and Y_UP documents, node
// transforms, a non-convex robot, overlapping meshes; the robot centre and every polygon checked
// exactly; and every bad config or mesh refused with one line naming the file.
#include <gtest/gtest.h>

#include "canonical_rings.hpp"

#include <algorithm>
#include <atomic>
#include <cmath>
#include <filesystem>
#include <fstream>
#include <string>
#include <unistd.h>
#include <vector>

#include "collada.hpp"
#include "tightfit/import_omplapp.hpp"
#include "tightfit/validate.hpp"

namespace tightfit {
namespace {

namespace fs = std::filesystem;
using tightfit_support::collada_document;
using tightfit_support::extruded;
using tightfit_support::fan;
using tightfit_support::node_matrix;
using tightfit_support::UpAxis;

class Folder {
 public:
  Folder() {
    static std::atomic<int> counter{0};
    dir_ = fs::temp_directory_path() / ("tightfit-import-" + std::to_string(::getpid()) + "-" + std::to_string(counter++));
    fs::create_directories(dir_);
  }
  ~Folder() { fs::remove_all(dir_); }
  Folder(const Folder&) = delete;
  Folder& operator=(const Folder&) = delete;
  std::string path(const std::string& name) const { return (dir_ / name).string(); }
  std::string write(const std::string& name, const std::string& text) const {
    std::ofstream(path(name), std::ios::binary) << text;
    return path(name);
  }

 private:
  fs::path dir_;
};

using tightfit_support::canonical;

Polygon rect(double x0, double y0, double x1, double y1) { return {{x0, y0}, {x1, y0}, {x1, y1}, {x0, y1}}; }

tightfit_support::ColladaMesh box(UpAxis up, double x0, double y0, double x1, double y1, double h0 = 0, double h1 = 1,
                                  tightfit_support::Matrix4 m = tightfit_support::kIdentity) {
  return extruded(up, rect(x0, y0, x1, y1), fan(4), h0, h1, m);
}

/// The S-tetromino (non-convex), symmetric under the half turn about (1.5, 1), triangulated by two
/// rectangles that overlap along [1, 2] x {1} (T-junctions) and swap under that turn, so that every
/// vertex assimp makes has its mirror image: the mean of the vertices is (1.5, 1) exactly.
const Polygon kS = {{0, 0}, {2, 0}, {2, 1}, {3, 1}, {3, 2}, {1, 2}, {1, 1}, {0, 1}};
const std::vector<std::array<int, 3>> kSFaces = {{0, 1, 2}, {0, 2, 7}, {6, 3, 4}, {6, 4, 5}};

std::string cfg_text(const std::string& robot, const std::string& world, const std::string& extra = "") {
  return "[problem]\nname = test\nrobot = " + robot + "\nworld = " + world +
         "\nstart.x = 5\nstart.y = 5\nstart.theta = 0\ngoal.x = 8\ngoal.y = 8\ngoal.theta = 1.5\n" + extra +
         "\n[benchmark]\ntime_limit = 10\n[planner]\nrrt =\nrrt =\n";
}

const std::string kVolume = "volume.min.x = 0\nvolume.min.y = 0\nvolume.max.x = 10\nvolume.max.y = 10\n";

/// A valid problem in `f`: the S robot (Z_UP, turned and moved by its node) and a 10 x 10 frame.
std::string write_problem(const Folder& f, const std::string& extra = kVolume) {
  f.write("robot.dae", collada_document(UpAxis::z_up, {extruded(UpAxis::z_up, kS, kSFaces, 0, 1, node_matrix(1, 1, 10, 0, 20))}));
  f.write("world.dae", collada_document(UpAxis::z_up, {box(UpAxis::z_up, -1, -1, 11, 0), box(UpAxis::z_up, -1, 10, 11, 11),
                                                       box(UpAxis::z_up, -1, -1, 0, 11), box(UpAxis::z_up, 10, -1, 11, 11)}));
  return f.write("problem.cfg", cfg_text("robot.dae", "world.dae", extra));
}

std::string error_of(const std::string& cfg) {
  try {
    (void)import_omplapp(cfg);
  } catch (const SceneError& e) {
    return e.what();
  }
  return "";
}

TEST(ImportOmplapp, ZUpRobotWithANodeTransformIsCentredOnTheMeanOfItsVertices) {
  Folder f;
  const OmplappProblem p = import_omplapp_problem(write_problem(f));
  // The node turns the file about its y axis by a quarter turn, i.e. the plane (file x, file z) by
  // -90 degrees, then moves it by (10, 20) in the plane: the centre (1.5, 1) goes to (11, 18.5).
  EXPECT_EQ(p.robot_center.x, 11.0);
  EXPECT_EQ(p.robot_center.y, 18.5);
  EXPECT_EQ(p.robot_pieces, 1u);
  EXPECT_EQ(p.robot_gap_closed, 0.0);
  // In the robot frame: the S turned by -90 degrees about its centre.
  Polygon expected;
  for (const Vec2& v : kS) expected.push_back({v.y - 1.0, -(v.x - 1.5)});
  EXPECT_EQ(canonical(p.scene.robot), canonical(expected));
  EXPECT_EQ(p.scene.name, "test");
  EXPECT_EQ(p.scene.start, (Pose{5, 5, 0}));
  EXPECT_EQ(p.scene.goal, (Pose{8, 8, 1.5}));
}

TEST(ImportOmplapp, ZUpWorldIsItsFootprintCutAlongItsHole) {
  Folder f;
  const OmplappProblem p = import_omplapp_problem(write_problem(f));
  // The frame [-1, 11]^2 without (0, 10)^2, made of four overlapping walls, cut at x = 5.
  EXPECT_EQ(canonical(p.scene.obstacles),
            (std::vector<Polygon>{{{-1, -1}, {5, -1}, {5, 0}, {0, 0}, {0, 10}, {5, 10}, {5, 11}, {-1, 11}},
                                  {{5, -1}, {11, -1}, {11, 11}, {5, 11}, {5, 10}, {10, 10}, {10, 0}, {5, 0}}}));
  EXPECT_EQ(p.world_triangles, 4u * (2 * 2 + 2 * 4));
  EXPECT_EQ(p.world_parts_skipped, 0u);
}

TEST(ImportOmplapp, TheBoundaryIsTheVolumeEnlargedByTheRobotRadius) {
  Folder f;
  const OmplappProblem p = import_omplapp_problem(write_problem(f));
  EXPECT_TRUE(p.volume_given);
  EXPECT_EQ(p.volume.lo, (Vec2{0, 0}));
  EXPECT_EQ(p.volume.hi, (Vec2{10, 10}));
  const double r = std::sqrt(1.5 * 1.5 + 1.0 * 1.0);  // the S's corners are 1.5 and 1 from its centre
  EXPECT_EQ(p.scene.robot_radius(), r);
  EXPECT_TRUE(p.scene.boundary_given);
  EXPECT_EQ(canonical(p.scene.boundary), canonical(rect(-r, -r, 10 + r, 10 + r)));
}

TEST(ImportOmplapp, WithoutAVolumeTheWorldsBoundingBoxBoundsTheReferencePoint) {
  Folder f;
  const OmplappProblem p = import_omplapp_problem(write_problem(f, ""));
  EXPECT_FALSE(p.volume_given);
  EXPECT_EQ(p.volume.lo, (Vec2{-1, -1}));
  EXPECT_EQ(p.volume.hi, (Vec2{11, 11}));
  const double r = p.scene.robot_radius();
  EXPECT_EQ(canonical(p.scene.boundary), canonical(rect(-1 - r, -1 - r, 11 + r, 11 + r)));
}

TEST(ImportOmplapp, YUpMeshesOverlapAndMoveByTheirNodes) {
  Folder f;
  // Y_UP: the plane is the file's (x, y).  The robot: a square moved by its node to (20, 30).  The
  // world: two squares [0, 4]^2, the second moved by (2, 2) by its node, overlapping the first.
  f.write("robot.dae", collada_document(UpAxis::y_up, {box(UpAxis::y_up, -1, -1, 1, 1, 0, 1, node_matrix(2, 0, 20, 30, 0))}));
  f.write("world.dae", collada_document(UpAxis::y_up, {box(UpAxis::y_up, 0, 0, 4, 4),
                                                       box(UpAxis::y_up, 0, 0, 4, 4, 0, 1, node_matrix(2, 0, 2, 2, 0))}));
  const OmplappProblem p = import_omplapp_problem(f.write("p.cfg", cfg_text("robot.dae", "world.dae", kVolume)));
  EXPECT_EQ(p.robot_center, (Vec2{20, 30}));
  EXPECT_EQ(canonical(p.scene.robot), canonical(rect(-1, -1, 1, 1)));
  EXPECT_EQ(canonical(p.scene.obstacles),
            (std::vector<Polygon>{{{0, 0}, {4, 0}, {4, 2}, {6, 2}, {6, 6}, {2, 6}, {2, 4}, {0, 4}}}));
}

TEST(ImportOmplapp, YUpNodeTurnsThePlane) {
  Folder f;
  // A quarter turn about the file's z axis (the up axis of the plane (x, y)) turns the robot by +90
  // degrees: the 4 x 2 bar becomes 2 x 4 in the robot frame.
  f.write("robot.dae", collada_document(UpAxis::y_up, {box(UpAxis::y_up, 0, 0, 4, 2, 0, 1, node_matrix(2, 1, 7, 7, 0))}));
  f.write("world.dae", collada_document(UpAxis::y_up, {box(UpAxis::y_up, 0, 0, 1, 1)}));
  const OmplappProblem p = import_omplapp_problem(f.write("p.cfg", cfg_text("robot.dae", "world.dae", kVolume)));
  EXPECT_EQ(p.robot_center, (Vec2{7 - 1, 7 + 2}));
  EXPECT_EQ(canonical(p.scene.robot), canonical(rect(-1, -2, 1, 2)));
}

TEST(ImportOmplapp, WorldMeshesOutOfTheRobotsHeightAreLeftOut) {
  Folder f;
  // OMPL.app collides in 3-D: a world mesh above the robot (heights 2..3 against 0..1) is never hit.
  f.write("robot.dae", collada_document(UpAxis::z_up, {box(UpAxis::z_up, -1, -1, 1, 1)}));
  f.write("world.dae", collada_document(UpAxis::z_up, {box(UpAxis::z_up, 0, 0, 1, 1), box(UpAxis::z_up, 3, 3, 4, 4, 2, 3)}));
  const OmplappProblem p = import_omplapp_problem(f.write("p.cfg", cfg_text("robot.dae", "world.dae", kVolume)));
  EXPECT_EQ(p.world_parts_skipped, 1u);
  EXPECT_EQ(canonical(p.scene.obstacles), (std::vector<Polygon>{rect(0, 0, 1, 1)}));
}

TEST(ImportOmplapp, ARobotOfBarsAGapApartIsJoinedIntoOnePolygonContainingThem) {
  Folder f;
  // Two 40 x 10 bars 0.125 apart (OMPL.app's Barriers robot is three bars 0.07 and 0.17 apart): the
  // gap is closed (it is under 1 % of the diagonal, 0.448); the centre is the bars' common centre.
  f.write("robot.dae", collada_document(UpAxis::z_up, {box(UpAxis::z_up, 0, 0, 40, 10), box(UpAxis::z_up, 0, 10.125, 40, 20.125)}));
  f.write("world.dae", collada_document(UpAxis::z_up, {box(UpAxis::z_up, 200, 200, 201, 201)}));
  const std::string vol = "volume.min.x = 0\nvolume.min.y = 0\nvolume.max.x = 300\nvolume.max.y = 300\n";
  const OmplappProblem p = import_omplapp_problem(f.write("p.cfg", cfg_text("robot.dae", "world.dae", vol)));
  EXPECT_EQ(p.robot_center, (Vec2{20, 10.0625}));
  EXPECT_EQ(p.robot_pieces, 2u);
  EXPECT_GE(p.robot_gap_closed, 0.125);
  EXPECT_LE(p.robot_gap_closed, 0.01 * std::hypot(40.0, 20.125));
  EXPECT_EQ(canonical(p.scene.robot), canonical(rect(-20, -10.0625, 20, 10.0625)));
  EXPECT_EQ(p.to_json().at("omplapp").at("robot_pieces_joined"), 2);
}

TEST(ImportOmplapp, TheSceneFileReadsBackAsTheSameScene) {
  Folder f;
  const OmplappProblem p = import_omplapp_problem(write_problem(f));
  const nlohmann::json j = p.to_json();
  EXPECT_EQ(j.at("omplapp").at("config"), "problem.cfg");
  EXPECT_EQ(j.at("omplapp").at("robot_center"), nlohmann::json::parse("[11.0, 18.5]"));
  const Scene back = parse_scene_text(j.dump());
  EXPECT_EQ(back.robot, p.scene.robot);
  EXPECT_EQ(back.obstacles, p.scene.obstacles);
  EXPECT_EQ(back.boundary, p.scene.boundary);
  EXPECT_EQ(back.start, p.scene.start);
  EXPECT_EQ(back.goal, p.scene.goal);
  // Start and goal are free in the frame: the imported problem is a plannable one.
  EXPECT_FALSE(check_pose(back, back.start).collision);
  EXPECT_FALSE(check_pose(back, back.goal).collision);
}

TEST(ImportOmplapp, TheNameDefaultsToTheConfigsFileName) {
  Folder f;
  write_problem(f);
  f.write("Nameless.cfg", "[problem]\nrobot = robot.dae\nworld = world.dae\nstart.x = 5\nstart.y = 5\nstart.theta = 0\n"
                          "goal.x = 8\ngoal.y = 8\ngoal.theta = 0\n");
  EXPECT_EQ(import_omplapp(f.path("Nameless.cfg")).name, "Nameless");
}

struct BadCfg {
  const char* name;
  std::string text;     ///< the config (written as bad.cfg beside a valid robot.dae and world.dae)
  std::string message;  ///< after "DIR/"
};

class BadConfig : public ::testing::TestWithParam<BadCfg> {};

TEST_P(BadConfig, IsRefusedWithOneLineNamingTheFileAndLine) {
  Folder f;
  write_problem(f);
  const std::string cfg = f.write("bad.cfg", GetParam().text);
  const std::string dir = fs::path(cfg).parent_path().string() + "/";
  // "DIR/" in the message stands for the folder (a mesh named in the config).
  std::string expected = dir;
  const std::string& m = GetParam().message;
  for (std::size_t from = 0;;) {
    const std::size_t at = m.find("DIR/", from);
    expected += m.substr(from, at == std::string::npos ? std::string::npos : at - from);
    if (at == std::string::npos) break;
    expected += dir;
    from = at + 4;
  }
  const std::string e = error_of(cfg);
  EXPECT_EQ(e, expected);
  EXPECT_EQ(e.find('\n'), std::string::npos);
}

const std::string kPose = "start.x = 5\nstart.y = 5\nstart.theta = 0\ngoal.x = 8\ngoal.y = 8\ngoal.theta = 0\n";

INSTANTIATE_TEST_SUITE_P(
    Cases, BadConfig,
    ::testing::Values(
        BadCfg{"empty", "", "bad.cfg: empty file"},
        BadCfg{"no_problem_section", "[benchmark]\ntime_limit = 1\n", "bad.cfg: no [problem] section"},
        BadCfg{"not_key_value", "[problem]\nrobot = robot.dae\nthis is not ini\n",
               "bad.cfg:3: expected \"key = value\", got \"this is not ini\""},
        BadCfg{"unclosed_section", "[problem\n", "bad.cfg:1: expected \"[section]\", got \"[problem\""},
        BadCfg{"binary", std::string("[problem]\nrobot = r\0b\n", 22), "bad.cfg:2: not a text line (NUL byte)"},
        BadCfg{"missing_robot", "[problem]\nworld = world.dae\n" + kPose, "bad.cfg: [problem]: missing key \"robot\""},
        BadCfg{"missing_world", "[problem]\nrobot = robot.dae\n" + kPose, "bad.cfg: [problem]: missing key \"world\""},
        BadCfg{"missing_goal_theta", "[problem]\nrobot = robot.dae\nworld = world.dae\nstart.x = 5\nstart.y = 5\n"
                                     "start.theta = 0\ngoal.x = 8\ngoal.y = 8\n",
               "bad.cfg: [problem]: missing key \"goal.theta\""},
        BadCfg{"empty_robot", "[problem]\nrobot =\nworld = world.dae\n" + kPose, "bad.cfg:2: [problem] robot: empty value"},
        BadCfg{"not_a_number", "[problem]\nrobot = robot.dae\nworld = world.dae\nstart.x = five\n",
               "bad.cfg:4: [problem] start.x: expected a number, got \"five\""},
        BadCfg{"trailing_junk", "[problem]\nrobot = robot.dae\nworld = world.dae\nstart.x = 5m\n",
               "bad.cfg:4: [problem] start.x: expected a number, got \"5m\""},
        BadCfg{"infinite", "[problem]\nrobot = robot.dae\nworld = world.dae\nstart.x = 1e999\n",
               "bad.cfg:4: [problem] start.x: not a finite number (1e999)"},
        BadCfg{"nan", "[problem]\nrobot = robot.dae\nworld = world.dae\nstart.x = nan\n",
               "bad.cfg:4: [problem] start.x: not a finite number (nan)"},
        BadCfg{"duplicate_key", "[problem]\nrobot = robot.dae\nrobot = world.dae\n",
               "bad.cfg:3: [problem] robot: given twice (first on line 2)"},
        BadCfg{"second_problem", "[problem]\nrobot = robot.dae\n[problem]\n", "bad.cfg:3: a second [problem] section"},
        BadCfg{"se3", "[problem]\nrobot = robot.dae\nworld = world.dae\n" + kPose + "start.z = 1\n",
               "bad.cfg:10: [problem] start.z: a 3-D (SE(3)) problem; only planar problems are imported"},
        BadCfg{"partial_volume", "[problem]\nrobot = robot.dae\nworld = world.dae\n" + kPose + "volume.min.x = 0\n",
               "bad.cfg: [problem]: missing key \"volume.min.y\" (volume.min.x is given; a volume needs all four bounds)"},
        BadCfg{"empty_volume", "[problem]\nrobot = robot.dae\nworld = world.dae\n" + kPose +
                                   "volume.min.x = 0\nvolume.min.y = 0\nvolume.max.x = 0\nvolume.max.y = 10\n",
               "bad.cfg:12: [problem] volume.max.x: 0 is not above volume.min.x 0"},
        BadCfg{"start_outside_volume", "[problem]\nrobot = robot.dae\nworld = world.dae\n" + kPose +
                                           "volume.min.x = 6\nvolume.min.y = 0\nvolume.max.x = 10\nvolume.max.y = 10\n",
               "bad.cfg:4: [problem] start.x: start (5, 5) lies outside the volume [6, 10] x [0, 10]"},
        BadCfg{"missing_robot_mesh", "[problem]\nrobot = nope.dae\nworld = world.dae\n" + kPose,
               "bad.cfg:2: [problem] robot: DIR/nope.dae: cannot read: No such file or directory"},
        BadCfg{"missing_world_mesh", "[problem]\nrobot = robot.dae\nworld = sub/nope.dae\n" + kPose,
               "bad.cfg:3: [problem] world: DIR/sub/nope.dae: cannot read: No such file or directory"},
        BadCfg{"mesh_is_a_folder", "[problem]\nrobot = .\nworld = world.dae\n" + kPose,
               "bad.cfg:2: [problem] robot: DIR/.: cannot read: is a directory"}),
    [](const ::testing::TestParamInfo<BadCfg>& i) { return std::string(i.param.name); });

/// The message for a problem whose robot file holds `robot_text` (the world is valid).
std::string robot_error(const Folder& f, const std::string& robot_text) {
  write_problem(f);
  f.write("robot.dae", robot_text);
  return error_of(f.path("problem.cfg"));
}

TEST(ImportOmplappMesh, MalformedFilesAreRefusedWithOneLineNamingTheMesh) {
  Folder f;
  const std::string prefix = f.path("problem.cfg") + ":3: [problem] robot: " + f.path("robot.dae") + ": ";
  const std::string good = collada_document(UpAxis::z_up, {box(UpAxis::z_up, 0, 0, 1, 1)});
  for (const std::string& text : {std::string("this is not a mesh"), good.substr(0, good.size() / 2),
                                  std::string("<?xml version=\"1.0\"?><COLLADA version=\"1.4.1\"><asset>")}) {
    const std::string e = robot_error(f, text);
    EXPECT_EQ(e.rfind(prefix + "assimp cannot import it: ", 0), 0u) << e;
    EXPECT_EQ(e.find('\n'), std::string::npos) << e;
  }
  EXPECT_EQ(robot_error(f, ""), prefix + "empty file");
}

TEST(ImportOmplappMesh, ADocumentWithoutGeometryHasNoMesh) {
  Folder f;
  // (assimp would make a skeleton mesh of the nodes for display, not geometry to plan with: that is
  // turned off.)
  EXPECT_EQ(robot_error(f, collada_document(UpAxis::z_up, {})),
            f.path("problem.cfg") + ":3: [problem] robot: " + f.path("robot.dae") + ": no mesh in the file");
}

TEST(ImportOmplappMesh, AMeshWithoutAreaInThePlaneIsRefused) {
  Folder f;
  // A rectangle in the file's x-y plane of a Z_UP document: assimp's x-y plane is the file's (x, z),
  // in which the rectangle is seen edge-on.
  tightfit_support::ColladaMesh wall;
  wall.positions = {{0, 0, 0}, {1, 0, 0}, {1, 1, 0}, {0, 1, 0}};
  wall.triangles = {{0, 1, 2}, {0, 2, 3}};
  EXPECT_EQ(robot_error(f, collada_document(UpAxis::z_up, {wall})),
            f.path("problem.cfg") + ":3: [problem] robot: " + f.path("robot.dae") + ": no triangle has area in the x-y plane");
}

TEST(ImportOmplappMesh, ARobotWithAHoleOrFarApartPiecesIsRefused) {
  Folder f;
  const std::string prefix = f.path("problem.cfg") + ":3: [problem] robot: " + f.path("robot.dae") + ": ";
  const std::string ring = collada_document(UpAxis::z_up, {box(UpAxis::z_up, 0, 0, 4, 1), box(UpAxis::z_up, 0, 3, 4, 4),
                                                           box(UpAxis::z_up, 0, 0, 1, 4), box(UpAxis::z_up, 3, 0, 4, 4)});
  EXPECT_EQ(robot_error(f, ring), prefix + "its footprint is 1 piece(s) with 1 hole(s), not joined by closing gaps up to 1% "
                                           "of its size; tightfit's robot is one simple polygon");
  const std::string apart = collada_document(UpAxis::z_up, {box(UpAxis::z_up, 0, 0, 1, 1), box(UpAxis::z_up, 2, 0, 3, 1)});
  EXPECT_EQ(robot_error(f, apart), prefix + "its footprint is 2 piece(s) with 0 hole(s), not joined by closing gaps up to 1% "
                                            "of its size; tightfit's robot is one simple polygon");
}

TEST(ImportOmplappMesh, AWorldOutOfTheRobotsHeightIsRefused) {
  Folder f;
  write_problem(f);
  f.write("world.dae", collada_document(UpAxis::z_up, {box(UpAxis::z_up, 0, 0, 1, 1, 5, 6)}));
  EXPECT_EQ(error_of(f.path("problem.cfg")), f.path("problem.cfg") + ":4: [problem] world: " + f.path("world.dae") +
                                                  ": no mesh reaches the robot's height range [0, 1]");
}

TEST(ImportOmplappPath, ReadsOneStateALine) {
  Folder f;
  const std::string file = f.write("p.path", "1 2 0.5\n\n-3.25 4e1 -1\n  7 8 9  \n");
  EXPECT_EQ(load_omplapp_path(file), (std::vector<Pose>{{1, 2, 0.5}, {-3.25, 40, -1}, {7, 8, 9}}));
}

TEST(ImportOmplappPath, BadLinesAreNamed) {
  Folder f;
  const auto error = [&](const std::string& text) {
    try {
      (void)load_omplapp_path(f.write("p.path", text));
    } catch (const SceneError& e) {
      return std::string(e.what());
    }
    return std::string();
  };
  EXPECT_EQ(error("1 2 3\n1 2\n"), f.path("p.path") + ":2: expected \"x y yaw\" (three finite numbers)");
  EXPECT_EQ(error("1 2 3 4\n"), f.path("p.path") + ":1: expected \"x y yaw\" (three finite numbers), got more");
  EXPECT_EQ(error("1 2 inf\n"), f.path("p.path") + ":1: expected \"x y yaw\" (three finite numbers)");
  EXPECT_EQ(error("\n\n"), f.path("p.path") + ": no state in the file");
  EXPECT_EQ(error(""), f.path("p.path") + ": empty file");
}

}  // namespace
}  // namespace tightfit
