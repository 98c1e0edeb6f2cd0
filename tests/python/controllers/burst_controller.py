"""A saccade controller that is not ours, for tests/python/test_pythonfmu.py: built into an FMU
with pythonfmu (``pythonfmu build -f burst_controller.py``) and coupled to eye.fmu through fmpy.

It closes the loop on the eye angle, like a burst-neuron model: from ``onset`` the agonist
fires a burst of ``burst`` gf and the antagonist pauses (``pause`` gf) until the eye angle it
receives reaches ``switch_fraction`` of the target; then both hold the seed's static step for
the target (20.6 + 2.35 A, 20.6 - 0.74 A gf). Positive targets only (muscle 1 agonist)."""

from pythonfmu import Fmi2Causality, Fmi2Initial, Fmi2Slave, Fmi2Variability, Real


class BurstController(Fmi2Slave):

    author = "oculomotor-fmu tests"
    description = "Closed-loop burst saccade controller (pythonfmu)"

    def __init__(self, **kwargs):
        super().__init__(**kwargs)
        self.target = 10.0
        self.onset = 0.05
        self.burst = 150.0
        self.pause = 0.5
        self.switch_fraction = 0.6
        self.theta = 0.0
        self.N1 = 20.6
        self.N2 = 20.6
        self.burst_ended = 0.0
        self._bursting_done = False
        for name in ("target", "onset", "burst", "pause", "switch_fraction"):
            self.register_variable(Real(name, causality=Fmi2Causality.parameter,
                                        variability=Fmi2Variability.tunable))
        self.register_variable(Real("theta", causality=Fmi2Causality.input))
        # initial="exact" (start = the values above): no InitialUnknowns needed, which
        # pythonfmu does not write
        for name in ("N1", "N2", "burst_ended"):
            self.register_variable(Real(name, causality=Fmi2Causality.output,
                                        initial=Fmi2Initial.exact))

    def do_step(self, current_time, step_size):
        t = current_time + step_size
        if not self._bursting_done and self.theta >= self.switch_fraction * self.target:
            self._bursting_done = True
            self.burst_ended = current_time
        if t < self.onset - 1e-9:
            self.N1, self.N2 = 20.6, 20.6
        elif not self._bursting_done:
            self.N1, self.N2 = self.burst, self.pause
        else:
            self.N1 = 20.6 + 2.35 * self.target
            self.N2 = 20.6 - 0.74 * self.target
        return True
