#!/usr/bin/env python3
"""Serves a gymnasium-style environment to SafePILCO over JSON lines (protocol version 1).

SafePILCO starts this script as a child process, writes one JSON request per line to its stdin
and reads one JSON reply per line from its stdout (docs/external-env-protocol.md).

    python3 safepilco_env_adapter.py CartPole-v1            # any registered gymnasium id
    python3 safepilco_env_adapter.py my_module:make_env     # a factory function of yours

or, from your own script:  from safepilco_env_adapter import serve; serve(my_env)

Only the standard library is needed; numpy and gymnasium are used when present. Anything the
environment prints goes to stderr, because stdout carries the protocol.
"""
import json
import math
import sys

PROTOCOL = 1


def _floats(values):
    if hasattr(values, "tolist"):  # numpy arrays and scalars
        values = values.tolist()
    if isinstance(values, (int, float)):
        values = [values]
    return [float(v) for v in values]


def _bounds(values):
    return [v if math.isfinite(v) else None for v in _floats(values)]


def _space(space):
    return {"low": _bounds(space.low), "high": _bounds(space.high)}


def _as_action(env, values):
    try:
        import numpy
    except ImportError:
        return values
    return numpy.asarray(values, dtype=getattr(env.action_space, "dtype", None) or float)


def _handle(env, name, message):
    command = message.get("cmd")
    if command == "spec":
        return {"protocol": PROTOCOL, "name": name,
                "observation_space": _space(env.observation_space),
                "action_space": _space(env.action_space)}
    if command == "reset":
        observation, _info = env.reset(seed=message.get("seed"))
        return {"observation": _floats(observation)}
    if command == "step":
        observation, reward, terminated, truncated, _info = env.step(
            _as_action(env, message["action"]))
        return {"observation": _floats(observation), "reward": float(reward),
                "terminated": bool(terminated), "truncated": bool(truncated)}
    raise ValueError("unknown command %r" % (command,))


def serve(env, name=None):
    """Answers requests on stdin until 'close' or end of input."""
    out = sys.stdout
    sys.stdout = sys.stderr  # stray prints must not corrupt the protocol
    name = name or getattr(getattr(env, "spec", None), "id", None) or type(env).__name__
    for line in sys.stdin:
        try:
            message = json.loads(line)
            if message.get("cmd") == "close":
                break
            reply = json.dumps(_handle(env, name, message), allow_nan=False)
        except Exception as error:  # reported to SafePILCO, which raises it as an error
            reply = json.dumps({"error": "%s: %s" % (type(error).__name__, error)})
        out.write(reply + "\n")
        out.flush()
    if hasattr(env, "close"):
        env.close()


def _make(target):
    if ":" in target:  # module:function
        import importlib
        module, function = target.split(":", 1)
        return getattr(importlib.import_module(module), function)()
    import gymnasium
    return gymnasium.make(target)


if __name__ == "__main__":
    if len(sys.argv) != 2:
        sys.exit("usage: safepilco_env_adapter.py <gymnasium id | module:function>")
    protocol_out = sys.stdout
    sys.stdout = sys.stderr  # also while the environment is being built
    environment = _make(sys.argv[1])
    sys.stdout = protocol_out
    serve(environment, sys.argv[1])
