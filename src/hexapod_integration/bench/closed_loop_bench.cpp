// closed_loop_bench: the controller and the simulator together. Prints `BENCH <name> key=value ...` lines
// (make bench collects them):
//   control.closed_loop      in-process Bullet + controller (the harness), walking 0.2 m/s on flat;
//   control.lockstep         the same run, under the name of the deterministic lockstep mode's blind loop (the
//                            controller's tick in the simulator's thread: what experiment.py runs by default);
//   estimation.drift.strips  the state estimator against ground truth over the paper's 4.5 m strips course,
//                            in-process, blind, realistic sensor profile: medians over five seeds;
//   control.lockstep.nodelets / .tcp
//                            the ROS lockstep loop (the wall-clock mode, and robots): roslaunch bullet_sim + the controller nodelet + a probe on a
//                            private master port, with the simulator in the controller's nodelet manager (as in
//                            the stack), then in a process of its own (the loop over TCP).
#include "hexapod_integration/closed_loop_harness.h"

#include <unistd.h>

#include <hexapod_description/statistics.h>

#include <cmath>
#include <cstdio>
#include <string>
#include <vector>

int main() {
  {
    const auto robot = hexapod_integration::loadRobot(HEXAPOD_DESCRIPTION_DIR);
    hexapod_integration::Scenario s;
    s.command.vx = 0.2;
    s.duration = 10.0;
    const auto r = hexapod_integration::run(robot, s);
    std::printf("BENCH control.closed_loop rtf=%.2f sim_time_s=%.1f tick_median_us=%.2f tick_p99_us=%.2f fell=%d "
                "slips=%d mean_speed=%.4f\n",
                r.rtf, r.sim_time, r.tick_us_median, r.tick_us_p99, r.fell, r.walk.slips, r.mean_speed);
    std::printf("BENCH control.lockstep rtf=%.2f sim_time_s=%.1f tick_median_us=%.2f loop=in_process mode=blind "
                "profile=realistic\n",
                r.rtf, r.sim_time, r.tick_us_median);
    std::fflush(stdout);
  }
  {
    const auto robot = hexapod_integration::loadRobot(HEXAPOD_DESCRIPTION_DIR);
    std::vector<double> pct, yaw, rp, vel, z;
    int fell = 0;
    for (int seed = 1; seed <= 5; ++seed) {
      hexapod_integration::Scenario s;
      s.terrain_file = std::string(HEXAPOD_SIM_TERRAIN_DIR) + "/strips.yaml";
      s.seed = seed;
      s.sensor_seed = static_cast<uint64_t>(seed);
      s.command.vx = 0.15;
      s.duration = 40.0;
      s.stop_at_x = 4.5;
      const auto r = hexapod_integration::run(robot, s);
      fell += r.fell;
      pct.push_back(r.est_pos_drift_pct);
      yaw.push_back(r.est_yaw_drift * 180 / M_PI);
      rp.push_back(r.est_rp_rms * 180 / M_PI);
      vel.push_back(r.est_vel_rms);
      z.push_back(r.est_z_err);
    }
    using hexapod_description::percentile;
    std::printf("BENCH estimation.drift.strips pos_pct=%.3f yaw_deg=%.3f rp_rms_deg=%.3f vel_rms=%.4f z_err_m=%.4f "
                "seeds=%zu fell=%d profile=realistic mode=blind\n",
                percentile(pct, 0.5), percentile(yaw, 0.5), percentile(rp, 0.5), percentile(vel, 0.5),
                percentile(z, 0.5), pct.size(), fell);
    std::fflush(stdout);
  }
  for (const std::string args : {"", " manager:= bench_name:=control.lockstep.tcp"}) {
    const int port = 20000 + static_cast<int>(getpid() % 20000);
    const std::string cmd = "ROS_MASTER_URI=http://localhost:" + std::to_string(port) + " timeout 150 roslaunch -p " +
                            std::to_string(port) + " --no-summary hexapod_integration lockstep_bench.launch" + args +
                            " 2>/dev/null";
    FILE* p = popen(cmd.c_str(), "r");
    bool printed = false;
    if (p) {
      char line[512];
      while (fgets(line, sizeof line, p))
        if (std::string(line).rfind("BENCH ", 0) == 0) {
          std::fputs(line, stdout);
          printed = true;
        }
      pclose(p);
    }
    if (!printed) std::fprintf(stderr, "closed_loop_bench: the ROS lockstep run (%s) printed no result\n", args.c_str());
  }
  return 0;
}
