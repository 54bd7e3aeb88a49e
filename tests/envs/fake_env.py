#!/usr/bin/env python3
"""A standard-library-only environment served through safepilco_env_adapter, with fault modes.

usage: fake_env.py <adapter dir> <mode>
   or: safepilco_env_adapter.py fake_env:make_env   (mode "ok"; this directory on PYTHONPATH)
The environment is a double integrator: v' = v + 0.1 u, x' = x + 0.1 v'; reward -x^2;
terminated when |x| > 5; truncated after 20 steps; reset x ~ U(-1, 1) from the seed, v = 0.
"""
import os
import random
import sys
import time

MODE = "ok"
INF = float("inf")
# Mode "drift-after-first": the first instance started in a directory behaves as "ok", every later
# one (counted in ./fake_env.instances) adds DRIFT to x each step: a plant that does not reproduce
# between two runs, as `safepilco pil` sees when its host and device plants differ.
DRIFT = 0.0


class Box:
    def __init__(self, low, high):
        self.low, self.high = low, high


class DoubleIntegrator:
    observation_space = Box([-INF, -10.0], [INF, 10.0])
    action_space = Box([-1.0], [1.0])

    def __init__(self):
        self.rng = random.Random(0)
        self.x = self.v = 0.0
        self.t = 0

    def reset(self, seed=None):
        if MODE == "error-on-reset":
            raise ValueError("cannot reset from seed %r" % (seed,))
        if seed is not None:
            self.rng = random.Random(seed)
        self.x, self.v, self.t = self.rng.uniform(-1.0, 1.0), 0.0, 0
        print("fake_env: reset")  # stray output must not break the protocol
        return [self.x, self.v], {}

    def step(self, action):
        if MODE == "die-on-step":
            os._exit(3)
        if MODE == "hang-on-step":
            time.sleep(3600)
        if MODE == "malformed-on-step":
            sys.__stdout__.write("this is not json\n")
            sys.__stdout__.flush()
        u = max(-1.0, min(1.0, action[0]))
        self.v += 0.1 * u
        self.x += 0.1 * self.v + DRIFT
        self.t += 1
        observation = [self.x, self.v]
        if MODE == "wrong-dim":
            observation.append(0.0)
        if MODE == "nan-on-step":
            observation[0] = float("nan")
        return observation, -self.x * self.x, abs(self.x) > 5.0, self.t >= 20, {}

    def close(self):
        if MODE == "linger":
            time.sleep(3600)


def make_env():
    return DoubleIntegrator()


if __name__ == "__main__":
    sys.path.insert(0, sys.argv[1])
    import safepilco_env_adapter

    MODE = sys.argv[2]
    if MODE == "crash-on-start":
        sys.exit(2)
    if MODE == "drift-after-first":
        try:
            with open("fake_env.instances") as f:
                started = int(f.read())
        except FileNotFoundError:
            started = 0
        with open("fake_env.instances", "w") as f:
            f.write(str(started + 1))
        DRIFT = 0.5 if started > 0 else 0.0
    if MODE == "bad-version":
        safepilco_env_adapter.PROTOCOL = 2
    safepilco_env_adapter.serve(make_env(), "double-integrator")
