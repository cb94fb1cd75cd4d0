// A minimal test harness for the C++ core: TEST(name) { CHECK(condition); ... } and one main
// that runs every test and prints "N passed, N failed".
#pragma once

#include <cstdio>
#include <functional>
#include <string>
#include <vector>

namespace camsync::testing {

struct TestCase {
    const char *name;
    std::function<void()> body;
};

inline std::vector<TestCase> &registry() {
    static std::vector<TestCase> tests;
    return tests;
}

inline int &failures() {
    static int count = 0;
    return count;
}

struct Register {
    Register(const char *name, std::function<void()> body) { registry().push_back({name, std::move(body)}); }
};

inline int run_all() {
    int passed = 0, failed = 0;
    for (const TestCase &test : registry()) {
        const int before = failures();
        test.body();
        const bool ok = failures() == before;
        std::printf("%s %s\n", ok ? "PASS" : "FAIL", test.name);
        (ok ? passed : failed) += 1;
    }
    std::printf("%d passed, %d failed\n", passed, failed);
    return failed == 0 ? 0 : 1;
}

}  // namespace camsync::testing

#define TEST(name)                                                                   \
    static void name();                                                              \
    static const camsync::testing::Register register_##name(#name, name);            \
    static void name()

#define CHECK(condition)                                                             \
    do {                                                                             \
        if (!(condition)) {                                                          \
            std::printf("  %s:%d: CHECK(%s) failed\n", __FILE__, __LINE__, #condition); \
            ++camsync::testing::failures();                                          \
        }                                                                            \
    } while (0)

#define CHECK_NEAR(a, b, tolerance)                                                          \
    do {                                                                                     \
        const double check_a = (a), check_b = (b);                                           \
        if (!(std::abs(check_a - check_b) <= (tolerance))) {                                 \
            std::printf("  %s:%d: %s = %.12g, expected %.12g (tolerance %g)\n", __FILE__, __LINE__, #a, \
                        check_a, check_b, static_cast<double>(tolerance));                   \
            ++camsync::testing::failures();                                                  \
        }                                                                                    \
    } while (0)

#define TEST_MAIN() \
    int main() { return camsync::testing::run_all(); }
