// Benchmarks of the simulator core (no ROS): physics step time standing and walking (a scripted
// tripod leg motion) on each shipped terrain, and depth-camera frame time at three resolutions.
// Prints `BENCH sim.physics.<terrain>[.walking][.realistic[.bullet_motor]] median_us= p99_us= rtf=` (.realistic: the
// realistic profile's actuators: torque lag, delay, implicit Coulomb joint friction; .bullet_motor: the same
// friction as Bullet joint-motor constraints, the reference it replaced), `BENCH sim.sensors.measure
// median_us= p99_us=` (SensorModel::measure of the realistic profile, 18 joints) and
// `BENCH sim.camera.<W>x<H>[.bullet] median_ms= p99_ms=`: the production Embree camera (with its sensor
// model), and `.bullet` the tests' Bullet rayTest oracle (the ray cast alone) that it is chosen over.
#include "../test/bullet_ray_camera.h"

#include <hexapod_description/robot_description.h>
#include <hexapod_description/statistics.h>
#include <hexapod_sim/depth_camera.h>
#include <hexapod_sim/sensor_model.h>
#include <hexapod_sim/simulator.h>

#include <algorithm>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <string>
#include <vector>

using namespace hexapod_sim;
using Clock = std::chrono::steady_clock;
using hexapod_description::percentile;

namespace {

const std::string kDir = HEXAPOD_SIM_DIR;

std::string path(const std::string& rel) {
  // installed layout first (share/hexapod_sim), then the source tree
  return kDir + "/" + rel;
}

void physics(const hexapod_description::RobotDescription& desc, const std::string& terrain, bool walking,
             bool realistic = false, bool bullet_motor = false) {
  SimConfig cfg;
  if (realistic) cfg.actuators = SensorProfile::realistic().actuators;
  if (bullet_motor) cfg.actuators.coulomb_solver = CoulombSolver::kBulletMotor;
  cfg.spawn_q = hexapod_description::stanceJointPositions(desc, 0.24, 0.23);
  cfg.spawn_position.z() = 0.27;
  Simulator sim(desc, loadTerrainFile(path("config/terrains/" + terrain + ".yaml")), cfg);
  JointCommandData cmd = JointCommandData::hold(cfg.spawn_q, 200.0, 4.0);
  sim.setCommand(cmd);
  for (int k = 0; k < 500; ++k) sim.step();
  const int n = 4000;
  std::vector<double> us;
  us.reserve(n);
  for (int k = 0; k < n; ++k) {
    if (walking) {  // tripods alternately lift and swing their hips at 1 Hz
      const double ph = 2 * M_PI * sim.time();
      for (const auto& leg : desc.legs) {
        const bool a = (leg.index % 2) == 0;
        const double s = a ? std::sin(ph) : -std::sin(ph);
        cmd.position[3 * leg.index] = cfg.spawn_q[3 * leg.index] + 0.25 * std::cos(ph) * (a ? 1 : -1);
        cmd.position[3 * leg.index + 1] = cfg.spawn_q[3 * leg.index + 1] + 0.35 * std::max(0.0, s);
      }
      sim.setCommand(cmd);
    }
    const auto t0 = Clock::now();
    sim.step();
    us.push_back(std::chrono::duration<double, std::micro>(Clock::now() - t0).count());
  }
  double mean = 0;
  for (double u : us) mean += u;
  mean /= n;
  // rtf from the mean step time (what a run achieves, including preemption by other processes) and
  // from the median (the simulator's own cost on a busy shared machine)
  std::printf("BENCH sim.physics.%s%s%s%s median_us=%.1f p99_us=%.1f rtf=%.1f rtf_median=%.1f\n", terrain.c_str(),
              walking ? ".walking" : "", realistic ? ".realistic" : "", bullet_motor ? ".bullet_motor" : "",
              percentile(us, 0.5), percentile(us, 0.99), 1000.0 / mean,
              1000.0 / percentile(us, 0.5));
  std::fflush(stdout);
}

/// Cost of SensorModel::measure() per tick (realistic profile) on a standing robot's states.
void sensors(const hexapod_description::RobotDescription& desc) {
  SimConfig cfg;
  cfg.spawn_q = hexapod_description::stanceJointPositions(desc, 0.24, 0.23);
  Simulator sim(desc, flatTerrain(), cfg);
  SensorModel model(SensorProfile::realistic(), sim.jointEffort(), cfg.dt, 1);
  std::vector<double> us;
  double sink = 0;
  for (int k = 0; k < 20000; ++k) {
    if (k % 100 == 0) sim.step();  // fresh truth now and then; the measurement cost does not depend on it
    const auto t0 = Clock::now();
    const auto d = model.measure(sim.state());
    us.push_back(std::chrono::duration<double, std::micro>(Clock::now() - t0).count());
    sink += d.gyro.x();
  }
  std::printf("BENCH sim.sensors.measure median_us=%.2f p99_us=%.2f (sink %.1g)\n", percentile(us, 0.5),
              percentile(us, 0.99), sink * 0);
  std::fflush(stdout);
}

/// Frame time of the Embree camera, or with `bullet_oracle` of the Bullet rayTest oracle.
void camera(const hexapod_description::RobotDescription& desc, int w, int h, bool bullet_oracle, const std::string& terrain,
            int frames) {
  SimConfig cfg;
  cfg.spawn_q = hexapod_description::stanceJointPositions(desc, 0.24, 0.23);
  Simulator sim(desc, loadTerrainFile(path("config/terrains/" + terrain + ".yaml")), cfg);
  CameraConfig cc;
  cc.width = w;
  cc.height = h;
  cc.noise_sigma0 = 0.001;
  cc.noise_sigma_quadratic = 0.002;
  DepthCamera cam(cc);
  cam.render(sim);  // scene build
  std::vector<double> ms;
  for (int k = 0; k < frames; ++k) {
    for (int s = 0; s < 33; ++s) sim.step();  // robot moves between frames (settling)
    const auto t0 = Clock::now();
    const DepthFrame f = bullet_oracle ? hexapod_sim_test::renderWithBulletRayTest(sim, cc) : cam.render(sim);
    ms.push_back(std::chrono::duration<double, std::milli>(Clock::now() - t0).count());
    if (f.points.empty()) std::fprintf(stderr, "empty frame\n");
  }
  std::printf("BENCH sim.camera.%dx%d%s median_ms=%.3f p99_ms=%.3f terrain=%s cpu_at_30hz_pct=%.1f\n", w, h,
              bullet_oracle ? ".bullet" : "", percentile(ms, 0.5), percentile(ms, 0.99),
              terrain.c_str(), 3.0 * percentile(ms, 0.5));
  std::fflush(stdout);
}

}  // namespace

int main() {
  const std::string desc_dir = kDir + "/../hexapod_description";
  const auto desc = hexapod_description::loadRobotDescription(desc_dir + "/urdf/hexapod.urdf",
                                                              desc_dir + "/config/robot.yaml");
  for (const std::string t : {"flat", "strips", "stairs", "stepping_stones", "random_blocks"}) {
    physics(desc, t, false);
    physics(desc, t, true);
  }
  for (const std::string t : {"flat", "strips"}) {
    physics(desc, t, false, true);
    physics(desc, t, true, true);
  }
  physics(desc, "flat", false, true, true);
  physics(desc, "flat", true, true, true);
  sensors(desc);
  for (auto [w, h] : {std::pair{80, 60}, std::pair{160, 120}, std::pair{320, 240}})
    camera(desc, w, h, false, "strips", 60);
  camera(desc, 160, 120, true, "strips", 10);
  return 0;
}
