// OMPL 1.5 (Debian's libompl-dev) on one hitch car scenario, with hitch's
// own certified collision checks (hitch-ompl-harness, C ABI). Not built by
// cargo, never needed by CI; compare.sh beside this directory builds it and
// runs it on every car problem of scenarios/families.
//
//   ompl_families PLANNER SECONDS SEED SCENARIO.toml [HITCH_WALL_LIMIT]
//
// PLANNER: `rrtconnect` (RRTConnect, stops at the first path or after
// SECONDS, then SimpleSetup::simplifySolution() to completion), `rrtstar`
// (RRT*, path length objective, runs the whole SECONDS), or `hitch:M`
// (hitch's car planner by `hitch plan --method M`, through the same
// library, with a wall-clock time limit HITCH_WALL_LIMIT, default SECONDS:
// hitch's time limits are the user's clock). OMPL's SECONDS are process
// CPU seconds (a termination condition on CLOCK_PROCESS_CPUTIME_ID), so
// that a loaded machine does not shorten OMPL's search; every run reports
// both its CPU and its wall time, measured by the same clocks for hitch
// and OMPL. The state space is OMPL's
// ReedsSheppStateSpace with the scenario's turning radius and bounds; the
// state validity checker is hitch_ompl_pose_valid and the motion validator
// hitch_ompl_motion_valid (the Reeds-Shepp shortest path between the two
// states certified by hitch_world::check::check_path, the margin of
// `hitch plan`), so OMPL accepts exactly the motions hitch accepts. One
// process per run with ompl::RNG::setSeed(SEED + 1) before any RNG exists: the
// run does not depend on the runs before it.
//
// Prints one CSV row (no header):
//   problem,planner,seed,solved,length,cpu_seconds,wall_seconds,cusps,ompl_length,certified,states
// The seconds are those of solve() (+ simplifySolution() for rrtconnect)
// or of hitch's plan (loading excluded on both sides); `solved` is 1 only
// for an exact solution; `length` and
// `cusps` are hitch's re-check of the returned path (its waypoints joined
// by Reeds-Shepp shortest paths, hitch_ompl_check_path), `ompl_length`
// OMPL's PathGeometric::length(), `certified` 1 if every piece of the
// returned path passes hitch's certificate. For hitch rows, `length` and
// `cusps` are the plan's (certified by construction), `ompl_length` its
// length again and `states` 0.
#include <ompl/base/MotionValidator.h>
#include <ompl/base/spaces/ReedsSheppStateSpace.h>
#include <ompl/geometric/SimpleSetup.h>
#include <ompl/geometric/planners/rrt/RRTConnect.h>
#include <ompl/geometric/planners/rrt/RRTstar.h>
#include <ompl/util/Console.h>
#include <ompl/util/RandomNumbers.h>

#include "../include/hitch_ompl.h"

#include <chrono>
#include <cmath>
#include <ctime>
#include <cstdio>
#include <cstdlib>
#include <memory>
#include <string>
#include <vector>

namespace ob = ompl::base;
namespace og = ompl::geometric;

using SE2 = ob::SE2StateSpace::StateType;

// hitch's certificate on the Reeds-Shepp shortest path between two states.
class HitchMotionValidator : public ob::MotionValidator {
  public:
    HitchMotionValidator(const ob::SpaceInformationPtr &si, const HitchOmplProblem *p)
        : ob::MotionValidator(si), p_(p) {}

    bool checkMotion(const ob::State *s1, const ob::State *s2) const override {
        const auto *a = s1->as<SE2>();
        const auto *b = s2->as<SE2>();
        bool ok = hitch_ompl_motion_valid(p_, a->getX(), a->getY(), a->getYaw(), b->getX(), b->getY(),
                                          b->getYaw()) == 1;
        if (ok)
            ++valid_;
        else
            ++invalid_;
        return ok;
    }

    // The last valid state by bisection on OMPL's interpolation: a prefix of
    // a shortest path is the shortest path to its end (up to ties), so the
    // prefix checked is the one OMPL drives; to 1/1024 of the motion.
    bool checkMotion(const ob::State *s1, const ob::State *s2,
                     std::pair<ob::State *, double> &lastValid) const override {
        if (checkMotion(s1, s2))
            return true;
        ob::State *mid = si_->allocState();
        double lo = 0.0, hi = 1.0;
        for (int i = 0; i < 10; ++i) {
            double t = 0.5 * (lo + hi);
            si_->getStateSpace()->interpolate(s1, s2, t, mid);
            if (checkMotion(s1, mid))
                lo = t;
            else
                hi = t;
        }
        if (lastValid.first != nullptr)
            si_->getStateSpace()->interpolate(s1, s2, lo, lastValid.first);
        lastValid.second = lo;
        si_->freeState(mid);
        return false;
    }

  private:
    const HitchOmplProblem *p_;
};

static double cpu_now() {
    timespec t;
    clock_gettime(CLOCK_PROCESS_CPUTIME_ID, &t);
    return double(t.tv_sec) + 1e-9 * double(t.tv_nsec);
}

static double wall_now() {
    return std::chrono::duration<double>(std::chrono::steady_clock::now().time_since_epoch()).count();
}

// The problem's name: the file name without directory and `.toml`.
static std::string problem_name(const std::string &file) {
    std::string name = file.substr(file.find_last_of('/') + 1);
    if (name.size() > 5 && name.compare(name.size() - 5, 5, ".toml") == 0)
        name.resize(name.size() - 5);
    return name;
}

int main(int argc, char **argv) {
    if (argc != 5 && argc != 6) {
        std::fprintf(stderr, "usage: %s rrtconnect|rrtstar|hitch:METHOD SECONDS SEED SCENARIO.toml [HITCH_WALL_LIMIT]\n",
                     argv[0]);
        return 2;
    }
    const std::string planner = argv[1];
    const double seconds = std::atof(argv[2]);
    const unsigned long seed = std::strtoul(argv[3], nullptr, 10);
    const std::string file = argv[4];
    const bool hitch = planner.rfind("hitch:", 0) == 0;
    if (planner != "rrtconnect" && planner != "rrtstar" && !hitch) {
        std::fprintf(stderr, "planner: %s is not rrtconnect, rrtstar or hitch:METHOD\n", planner.c_str());
        return 2;
    }
    if (!(seconds > 0.0)) {
        std::fprintf(stderr, "seconds: %s is not a positive number\n", argv[2]);
        return 2;
    }
    const double hitch_wall = argc == 6 ? std::atof(argv[5]) : seconds;
    if (!(hitch_wall > 0.0)) {
        std::fprintf(stderr, "hitch wall limit: %s is not a positive number\n", argv[5]);
        return 2;
    }
    // Before any RNG instance exists (the state space's sampler, the
    // planner's). OMPL refuses seed 0, so SEED s seeds OMPL with s + 1.
    ompl::RNG::setSeed(static_cast<std::uint_fast32_t>(seed + 1));
    ompl::msg::setLogLevel(ompl::msg::LOG_WARN);

    char err[512];
    HitchOmplProblem *p = hitch_ompl_load(file.c_str(), err, sizeof err);
    if (p == nullptr) {
        std::fprintf(stderr, "%s\n", err);
        return 1;
    }
    const std::string name = problem_name(file);
    if (hitch) {
        double length = -1;
        size_t cusps = 0;
        double c0 = cpu_now(), w0 = wall_now();
        int r = hitch_ompl_plan(p, planner.c_str() + 6, seed, hitch_wall, &length, &cusps);
        double c1 = cpu_now(), w1 = wall_now();
        if (r < 0) {
            std::fprintf(stderr, "planner: %s is not a hitch car method\n", planner.c_str());
            return 2;
        }
        std::printf("%s,%s,%lu,%d,%.10f,%.6f,%.6f,%zu,%.10f,%d,0\n", name.c_str(), planner.c_str(), seed, r, length,
                    c1 - c0, w1 - w0, cusps, length, r);
        hitch_ompl_free(p);
        return 0;
    }
    double start[3], goal[3], bounds[4];
    hitch_ompl_start(p, start);
    hitch_ompl_goal(p, goal);
    hitch_ompl_bounds(p, bounds);

    auto space = std::make_shared<ob::ReedsSheppStateSpace>(hitch_ompl_turning_radius(p));
    ob::RealVectorBounds b(2);
    b.setLow(0, bounds[0]);
    b.setLow(1, bounds[1]);
    b.setHigh(0, bounds[2]);
    b.setHigh(1, bounds[3]);
    space->setBounds(b);

    og::SimpleSetup ss(space);
    ob::SpaceInformationPtr si = ss.getSpaceInformation();
    ss.setStateValidityChecker([p](const ob::State *s) {
        const auto *q = s->as<SE2>();
        return hitch_ompl_pose_valid(p, q->getX(), q->getY(), q->getYaw()) == 1;
    });
    auto mv = std::make_shared<HitchMotionValidator>(si, p);
    si->setMotionValidator(mv);

    // OMPL's SE(2) bounds hold yaw in [-pi, pi]: a scenario heading of
    // 3.1416 is the same pose at 3.1416 - 2 pi (hitch's checks agree).
    ob::ScopedState<ob::SE2StateSpace> s0(space), s1(space);
    s0->setXY(start[0], start[1]);
    s0->setYaw(std::remainder(start[2], 2 * M_PI));
    s1->setXY(goal[0], goal[1]);
    s1->setYaw(std::remainder(goal[2], 2 * M_PI));
    ss.setStartAndGoalStates(s0, s1);
    if (planner == "rrtconnect")
        ss.setPlanner(std::make_shared<og::RRTConnect>(si));
    else
        ss.setPlanner(std::make_shared<og::RRTstar>(si));
    ss.setup();
    if (si->getMotionValidator() != mv) {
        std::fprintf(stderr, "OMPL replaced the motion validator\n");
        return 1;
    }

    double c0 = cpu_now(), w0 = wall_now();
    // CPU seconds, and a wall-clock cap of 20x for waits that use no CPU
    // (OMPL sleeps while it has no valid goal state).
    ob::PlannerStatus st = ss.solve(ob::PlannerTerminationCondition(
        [&] { return cpu_now() - c0 >= seconds || wall_now() - w0 >= 20 * seconds; }));
    bool solved = st == ob::PlannerStatus::EXACT_SOLUTION;
    if (solved && planner == "rrtconnect")
        ss.simplifySolution();
    double c1 = cpu_now(), w1 = wall_now();

    double length = -1, ompl_length = -1;
    size_t cusps = 0, states = 0;
    int certified = 0;
    if (solved) {
        og::PathGeometric &path = ss.getSolutionPath();
        ompl_length = path.length();
        states = path.getStateCount();
        std::vector<double> w;
        for (size_t i = 0; i < states; ++i) {
            const auto *q = path.getState(i)->as<SE2>();
            w.push_back(q->getX());
            w.push_back(q->getY());
            w.push_back(q->getYaw());
        }
        certified = hitch_ompl_check_path(p, w.data(), states, &length, &cusps);
    }
    std::printf("%s,%s,%lu,%d,%.10f,%.6f,%.6f,%zu,%.10f,%d,%zu\n", name.c_str(), planner.c_str(), seed,
                solved ? 1 : 0, length, c1 - c0, w1 - w0, cusps, ompl_length, certified, states);
    hitch_ompl_free(p);
    return 0;
}
