// CastingProblem: the one assembly of simulation, heat module, mould and
// coupling that `sphcast run`, `sphcast verify` and the tests share.
#include "case_input.h"
#include "casting_problem.h"

#include <deal.II/base/mpi.h>
#include <gtest/gtest.h>
#include <sphcast/common/input_error.h>
#include <string>

using namespace sphcast;

namespace
{
  /// A melt slab 4 x 5 mm at rest on a 4 x 5 mm block mould (2D, periodic
  /// in x); @p heat and @p mould switch the heat module and the mould.
  std::string
  slab_text(const bool heat, const bool mould)
  {
    return std::string("set Dimension = 2\n"
                       "subsection Geometry\n"
                       "  set Particle spacing = 0.0005\n"
                       "  set Fluid boxes = 0,0.005 : 0.004,0.01\n"
                       "  set Solid boxes = 0,0.0035 : 0.004,0.005\n"
                       "  set Domain = 0,0.003 : 0.004,0.0105\n"
                       "  set Periodic = x\n"
                       "end\n"
                       "subsection Flow\n  set Enabled = false\nend\n"
                       "subsection Heat\n  set Enabled = ") +
           (heat ? "true" : "false") +
           "\n"
           "  set Initial melt temperature = 700\n"
           "  set Conductivity table = 0:90\n"
           "  set Specific heat table = 0:1100\nend\n"
           "subsection Solidification\n  set Enabled = false\nend\n"
           "subsection Coupling\n  set Sub-steps = 5\nend\n"
           "subsection Mould\n  set Enabled = " +
           (mould ? "true" : "false") +
           "\n"
           "  set Cavity boundaries = top\n"
           "  set Initial temperature = 200\n"
           "  subsection Mesh\n    set Source = block\n"
           "    set Block size = 0.004, 0.005\n"
           "    set Block cells = 1, 10\n  end\n"
           "  subsection Materials\n    set Assignment = mould: h13_steel\n"
           "  end\n"
           "end\n";
  }

  /// The parameters of @p text, declared as for `sphcast run`.
  void
  parse(dealii::ParameterHandler &prm, const std::string &text)
  {
    declare_case_parameters(prm, CaseKind::run);
    prm.parse_input_from_string(text, "slab.prm");
  }

  CastingProblemOptions
  serial()
  {
    CastingProblemOptions o;
    o.mpi_communicator = MPI_COMM_SELF;
    return o;
  }
} // namespace

// With a mould: heat module, mould and coupling; a step is one coupling
// step of K = 5 SPH steps.
TEST(CastingProblem, CoupledCaseHasEveryPart)
{
  dealii::ParameterHandler prm;
  parse(prm, slab_text(true, true));
  CastingProblem<2> problem(prm, "slab.prm", serial());
  ASSERT_TRUE(problem.heat_module());
  ASSERT_NE(problem.mould(), nullptr);
  ASSERT_NE(problem.coupling(), nullptr);
  EXPECT_TRUE(problem.scene_settings().heat_enabled);
  problem.step();
  EXPECT_EQ(problem.simulation().n_steps(), 5u);
  EXPECT_GT(problem.time(), 0.);
  EXPECT_EQ(problem.time(), problem.coupling()->time());
}

// Without a mould the problem steps the simulation alone; without heat it
// has no heat module.
TEST(CastingProblem, PartsFollowTheSwitches)
{
  {
    dealii::ParameterHandler prm;
    parse(prm, slab_text(true, false));
    CastingProblem<2> problem(prm, "slab.prm", serial());
    EXPECT_TRUE(problem.heat_module());
    EXPECT_EQ(problem.mould(), nullptr);
    EXPECT_EQ(problem.coupling(), nullptr);
    problem.step();
    EXPECT_EQ(problem.simulation().n_steps(), 1u);
  }
  {
    dealii::ParameterHandler prm;
    parse(prm, slab_text(false, false));
    CastingProblem<2> problem(prm, "slab.prm", serial());
    EXPECT_FALSE(problem.heat_module());
    EXPECT_FALSE(problem.scene_settings().heat_enabled);
  }
}

// The caller's cap on the step and thread count apply on top of the case.
TEST(CastingProblem, OptionsCapTheStepAndSetTheThreads)
{
  dealii::ParameterHandler prm;
  parse(prm, slab_text(true, false));
  CastingProblemOptions options = serial();
  options.max_time_step         = 1e-5;
  options.n_threads             = 1;
  CastingProblem<2> problem(prm, "slab.prm", options);
  EXPECT_EQ(problem.scene_settings().max_time_step, 1e-5);
  EXPECT_EQ(problem.scene_settings().n_threads, 1u);
  problem.step();
  EXPECT_LE(problem.time(), 1e-5 * (1. + 1e-12));
}

// A mould needs the heat module: refused as input, naming Mould/Enabled.
TEST(CastingProblem, MouldWithoutHeatIsRefused)
{
  dealii::ParameterHandler prm;
  parse(prm, slab_text(false, true));
  try
    {
      CastingProblem<2> problem(prm, "slab.prm", serial());
      FAIL() << "a mould without heat was accepted";
    }
  catch (const InputError &e)
    {
      EXPECT_EQ(e.parameter, "Mould/Enabled");
    }
}

// The state saved from one problem loads into another built from the same
// case, which then continues from the same time.
TEST(CastingProblem, StateRoundTrip)
{
  dealii::ParameterHandler prm;
  parse(prm, slab_text(true, true));
  CastingProblem<2> a(prm, "slab.prm", serial());
  a.step();
  a.step();
  StateArchive state;
  a.save_state(state);
  CastingProblem<2> b(prm, "slab.prm", serial());
  b.load_state(state);
  EXPECT_EQ(b.time(), a.time());
  EXPECT_EQ(b.simulation().n_steps(), a.simulation().n_steps());
  a.step();
  b.step();
  EXPECT_EQ(b.time(), a.time());
  EXPECT_EQ(b.mould()->stored_energy(), a.mould()->stored_energy());
}
