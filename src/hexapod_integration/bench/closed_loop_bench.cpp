// closed_loop_bench: the controller and the simulator together. Prints `BENCH <name> key=value ...` lines
// (make bench collects them):
//   control.closed_loop      in-process Bullet + controller (the harness), walking 0.2 m/s on flat;
//   control.lockstep(.tcp)   the ROS lockstep loop: roslaunch bullet_sim + the controller nodelet + a probe on a
//                            private master port, with the simulator in the controller's nodelet manager (as in
//                            the stack), then in a process of its own (the loop over TCP).
#include "hexapod_integration/closed_loop_harness.h"

#include <unistd.h>

#include <cstdio>
#include <string>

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
