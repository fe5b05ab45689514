#pragma once
// What the GPU tests that run `headon conformance`'s checks share: the conformance inputs (a
// synthetic scene and real 7-Scenes frames, loaded once) and the assertion that every check passed.
#include <cstdio>
#include <cstdlib>
#include <string>
#include <vector>

#include <gtest/gtest.h>

#include "compute/common/conformance.h"
#include "compute/conformance/inputs.h"

namespace headon::test {

inline const conformance::Inputs& conformance_inputs() {
    static auto loaded = conformance::load_inputs(std::string(HEADON_SHARED_DIR) + "/data/rgbd/7scenes_redkitchen");
    if (!loaded) {
        std::fprintf(stderr, "conformance inputs: %s\n", loaded.error().reason.c_str());
        std::abort();
    }
    return *loaded;
}

inline void expect_all_pass(const std::vector<conformance::Check>& checks, size_t expected) {
    EXPECT_EQ(checks.size(), expected);
    for (const auto& c : checks)
        EXPECT_TRUE(c.passed) << c.name << ": max " << c.max_err << " rms " << c.rms_err << " tol " << c.tolerance << " "
                              << c.detail;
}

}  // namespace headon::test
