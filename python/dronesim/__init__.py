"""dronesim from Python: the simulator's own loop (the Session behind `dronesim run` and `dronesim
gui`), with numpy arrays in and out.

    import dronesim
    sim = dronesim.Simulation("scenes/default.yaml", seed=0,
                              overrides={"drones[d0].controller.gains.kp": [10, 10, 10]})
    sim.run_until(2.0)
    s = sim.state()          # numpy arrays: position (N, 3), quaternion (N, 4), ...
    sim.set_targets(s["position"] + [0, 0, 1])
    sim.step(500)            # physics ticks
    print(sim.summary()["drones"][0]["final_error_m"])

Units and frames as in DESIGN.md: SI, world frame z up, quaternions (w, x, y, z) body to world,
body rates in the body frame, rotor speeds in rad/s. Bad scenes and overrides raise SceneError
(with file, line, column, field, message: the facts of the command line's one-line error); arrays
of the wrong shape, NaN and values out of range raise ValueError.
"""
import json as _json
import sys

from . import _core
from ._core import SceneError, step_many

__all__ = ["Simulation", "SceneError", "step_many", "envs"]

#: The source tree this module was built from (scenes/, assets/).
SOURCE_ROOT = _core.source_root


def _stop_cleanly_on_sigterm():
    """SIGTERM, left at its default, kills the interpreter where it stands and leaves the
    telemetry's .tmp behind; as SystemExit it unwinds, and the uncommitted files are removed.
    Only where no handler was set, and only from the main thread (where Python allows it)."""
    import signal
    import threading
    if threading.current_thread() is threading.main_thread() and signal.getsignal(signal.SIGTERM) == signal.SIG_DFL:
        signal.signal(signal.SIGTERM, lambda signum, frame: sys.exit(128 + signum))


class Simulation(_core.Simulation):
    """One simulated world, stepped from Python.

    scene: a scene file (YAML, scenes/README.md), or, with text=..., the name that text goes by
        in messages and the place models are looked up from.
    seed: the turbulence seed (default: the scene's).
    overrides: {key path: value}, applied to the scene before it is loaded, exactly as
        `dronesim sweep --set` does: "world.wind.velocity", "drones[cf].controller.gains.kp",
        "drones[0].position", "drones[*].controller.type".
    out_dir: also write telemetry.csv and summary.json there (committed by close()), the same
        bytes `dronesim run` writes for the same scene, seed and ticks, and plots.png.
    text: the scene as YAML text instead of a file (at most 16 MiB, as files).
    max_work, max_memory, max_output: the run budget of `dronesim run` (--max-work drone-ticks,
        --max-memory and --max-output bytes), checked before each step, run_until and step_many
        for the ticks asked: ValueError past it, before any tick is taken.

    Ctrl-C (SIGINT) raises KeyboardInterrupt within 4096 ticks of a long step; with out_dir,
    SIGTERM ends the interpreter as SystemExit so that no .tmp is left behind.

    Stepping (step, run_until) releases the GIL. Commands (targets, gains, pushes, rotor
    commands) take effect at the next tick boundary, as in the window and in recordings.
    """

    def __init__(self, scene, seed=None, overrides=None, out_dir="", text="", max_work=1e10, max_memory=4 * 2**30,
                 max_output=10 * 2**30):
        if seed is not None:
            if isinstance(seed, bool) or not isinstance(seed, int) or not 0 <= seed <= 2**53:
                raise ValueError("seed: must be a whole number from 0 to 2^53")
        if not isinstance(text, str):
            raise ValueError("text: expected the scene as a str")
        super().__init__(str(scene), seed, dict(overrides or {}), str(out_dir), text, float(max_work), float(max_memory),
                         float(max_output))
        if out_dir:
            _stop_cleanly_on_sigterm()
        if self.scripted_inputs:
            import warnings
            warnings.warn(f"{scene}: its {self.scripted_inputs} scripted GUI input events (click, key, set, select) "
                          "are played by the window and `dronesim run`, not by the Python module", stacklevel=2)

    def summary(self):
        """The run's metrics so far (the summary.json of `dronesim run`), as a dict."""
        return _json.loads(self.summary_json())

    def close(self):
        """Ends the run; with out_dir, commits telemetry.csv, summary.json and plots.png. Returns the summary."""
        return _json.loads(super().close())

    def plot(self, path):
        """Draws the run so far into the PNG `path`: `dronesim run`'s plots.png (position against
        reference per axis, attitude error, thrust, rotor speeds; the swarm's aggregates past 8
        drones), through gnuplot. RuntimeError when it cannot be drawn (gnuplot missing)."""
        super().plot(str(path))

    def render(self, size=(640, 480), camera=None, depth=False, segmentation=False):
        """An (h, w, 3) uint8 image of the world (EGL, off-screen): the scene's camera, or
        camera={"position": [x, y, z], "look_at": [x, y, z], "up": [x, y, z], "fov_deg": 60,
        "near": m, "far": m} or {"follow": name, "distance": 3}, with the scene view's switches
        ("shadows", "targets", "trails", "wind_arrow": bool). With depth or segmentation, a dict
        {"rgb", "depth" (h, w) float32 m along the view axis (inf: nothing), "segmentation" (h, w)
        int32 ids (0 sky, 1 ground, obstacles, drones: see obstacles() and drone_names)}."""
        w, h = size
        return super().render(int(w), int(h), camera, depth, segmentation)

    def __enter__(self):
        return self

    def __exit__(self, *exc):
        self.close()
        return False


from . import envs  # noqa: E402  (after Simulation, which it builds on)
