// Optional timing and agreement harness against OMPL 1.5 (Debian's
// libompl-dev). Not built by cargo, never needed by CI. Run via
// ompl_compare.sh, which builds it and runs it beside hitch's `rate` probe
// on the same seeded queries.
//
//   g++ -O2 -std=c++17 -I/usr/include/ompl-1.5 -I/usr/include/eigen3 \
//       ompl_bench.cpp -o /tmp/ompl_bench -lompl
//   /tmp/ompl_bench [tests/data/car_oracle.csv]
#include <ompl/base/spaces/DubinsStateSpace.h>
#include <ompl/base/spaces/ReedsSheppStateSpace.h>

#include <chrono>
#include <cmath>
#include <cstdint>
#include <cstdio>
#include <fstream>
#include <sstream>
#include <string>
#include <vector>

namespace ob = ompl::base;

// SplitMix64, identical to benches/car.rs and `hitch-probe car rate`.
struct Rng {
    uint64_t s;
    double unit() {
        s += 0x9E3779B97F4A7C15ull;
        uint64_t z = s;
        z = (z ^ (z >> 30)) * 0xBF58476D1CE4E5B9ull;
        z = (z ^ (z >> 27)) * 0x94D049BB133111EBull;
        return double((z ^ (z >> 31)) >> 11) / double(1ull << 53);
    }
};

struct Q { double x0, y0, t0, x1, y1, t1; };

static void set(ob::State *s, double x, double y, double t) {
    auto *st = s->as<ob::SE2StateSpace::StateType>();
    st->setXY(x, y);
    st->setYaw(t);
}

template <class Space>
static double rate(Space &sp, const std::vector<Q> &qs, int reps, double &sink) {
    ob::State *a = sp.allocState(), *b = sp.allocState();
    auto t0 = std::chrono::steady_clock::now();
    for (int r = 0; r < reps; ++r)
        for (const Q &q : qs) {
            set(a, q.x0, q.y0, q.t0);
            set(b, q.x1, q.y1, q.t1);
            sink += sp.distance(a, b);
        }
    double dt = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
    sp.freeState(a);
    sp.freeState(b);
    return double(reps) * double(qs.size()) / dt;
}

int main(int argc, char **argv) {
    Rng rng{7};
    const double pi = M_PI;
    std::vector<Q> qs;
    for (int i = 0; i < 4096; ++i) {
        Q q;
        q.x0 = 20 * rng.unit() - 10; q.y0 = 20 * rng.unit() - 10; q.t0 = 2 * pi * rng.unit() - pi;
        q.x1 = 20 * rng.unit() - 10; q.y1 = 20 * rng.unit() - 10; q.t1 = 2 * pi * rng.unit() - pi;
        qs.push_back(q);
    }
    ob::DubinsStateSpace ds(1.0);
    ob::ReedsSheppStateSpace rs(1.0);
    double sink = 0;
    double rd = rate(ds, qs, 100, sink);
    double rr = rate(rs, qs, 30, sink);
    std::printf("ompl dubins %.3f M/s  reeds_shepp %.3f M/s  (checksum %.3f)\n", rd / 1e6, rr / 1e6, sink);

    if (argc > 1) {
        // Agreement with the 40-digit oracle.
        std::ifstream f(argv[1]);
        std::string line;
        std::getline(f, line);
        int n = 0, bad_d = 0, bad_r = 0;
        double max_d = 0, max_r = 0;
        ob::State *a = ds.allocState(), *b = ds.allocState();
        set(a, 0, 0, 0);
        while (std::getline(f, line)) {
            std::stringstream ss(line);
            std::string c[7];
            for (int i = 0; i < 7; ++i) std::getline(ss, c[i], ',');
            set(b, std::stod(c[0]), std::stod(c[1]), std::stod(c[2]));
            double ed = std::fabs(ds.distance(a, b) - std::stod(c[3]));
            double er = std::fabs(rs.distance(a, b) - std::stod(c[5]));
            max_d = std::max(max_d, ed);
            max_r = std::max(max_r, er);
            bad_d += ed > 1e-9;
            bad_r += er > 1e-9;
            ++n;
        }
        std::printf("ompl vs oracle on %d queries: dubins %d off by > 1e-9 (max %.3g), reeds_shepp %d (max %.3g)\n",
                    n, bad_d, max_d, bad_r, max_r);
    }
    return 0;
}
