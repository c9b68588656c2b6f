// etc/bashrc, sourced in a clean bash with some variables set first: what
// it leaves in the environment the applications run in.

#include "TestSupport.H"

#include <gtest/gtest.h>

#include <string>

namespace test = gearSPH::test;

namespace
{

// GOMP_SPINCOUNT and OMP_WAIT_POLICY after `setFirst; . etc/bashrc`, as
// "GOMP_SPINCOUNT=...;OMP_WAIT_POLICY=..." ("unset" for a variable not set).
std::string openMPWaitAfterBashrc(const std::string& setFirst)
{
    const test::TempDir tmp("EnvironmentTest");
    const std::string script = "env -u GOMP_SPINCOUNT -u OMP_WAIT_POLICY bash -c '" + setFirst
        + " . \"" + std::string(GEARSPH_PROJECT_DIR) + "/etc/bashrc\" && "
        "echo \"GOMP_SPINCOUNT=${GOMP_SPINCOUNT-unset};OMP_WAIT_POLICY=${OMP_WAIT_POLICY-unset}\"'"
        " > '" + (tmp.dir/"out").string() + "' 2>&1";
    EXPECT_EQ(test::runShell(script), 0) << tmp.read("out");
    std::string out = tmp.read("out");
    while (!out.empty() && out.back() == '\n') out.pop_back();
    return out;
}

}  // namespace

// Idle OpenMP threads spin briefly, then sleep: with libgomp's default
// (300,000 spins) two runs sharing the cores each ran up to ten times
// slower. A setting of the user's own is kept.
TEST(Environment, bashrcLimitsIdleSpinningUnlessTheUserSetsItself)
{
    EXPECT_EQ(openMPWaitAfterBashrc(""), "GOMP_SPINCOUNT=1000;OMP_WAIT_POLICY=unset");
    EXPECT_EQ(openMPWaitAfterBashrc("export GOMP_SPINCOUNT=300000;"),
              "GOMP_SPINCOUNT=300000;OMP_WAIT_POLICY=unset");
    EXPECT_EQ(openMPWaitAfterBashrc("export OMP_WAIT_POLICY=active;"),
              "GOMP_SPINCOUNT=unset;OMP_WAIT_POLICY=active");
}
