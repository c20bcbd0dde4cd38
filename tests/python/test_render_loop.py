"""render_frame(): the call for a loop keeps its renderer with the simulation."""
import numpy as np
import pytest

import dmiasim
from conftest import FIG7

pytestmark = pytest.mark.skipif(not dmiasim.HAVE_RENDER, reason="this build has no renderer")


def test_render_frame_reuses_one_renderer_per_simulation_and_width():
    sim = dmiasim.Simulation(str(FIG7), "astar")
    sim.reset()
    r = dmiasim._renderer_for(sim, 200)
    assert dmiasim._renderer_for(sim, 200) is r
    assert dmiasim._renderer_for(sim, 240) is not r
    frames = []
    for _ in range(3):
        sim.step()
        frames.append(dmiasim.render_frame(sim, width_px=200))
    assert frames[0].shape[1] == 200 and frames[0].dtype == np.uint8
    assert np.array_equal(frames[-1], dmiasim.Renderer(sim, 200).render(sim))
    assert not np.array_equal(frames[0], frames[-1])


def test_a_reset_with_another_seed_gets_a_new_renderer():
    sim = dmiasim.Simulation(str(FIG7), "astar")
    sim.reset(seed=1)
    old = dmiasim.Renderer(sim, 160)
    before = dmiasim._renderer_for(sim, 160)
    sim.reset(seed=2)
    assert dmiasim._renderer_for(sim, 160) is not before
    assert dmiasim.render_frame(sim, width_px=160).shape[1] == 160
    with pytest.raises(ValueError, match="this Renderer was made for another model"):
        old.render(sim)


def test_render_arguments_are_checked():
    with pytest.raises(TypeError, match="simulation: expected a dmiasim.Simulation"):
        dmiasim.render_frame(42)
    sim = dmiasim.Simulation(str(FIG7), "astar")
    with pytest.raises(ValueError, match="width_px: 8 is outside 16..16384"):
        dmiasim.render_frame(sim, width_px=8)
