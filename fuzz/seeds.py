"""Writes the hand-made seed inputs of fuzz/corpus/ (run from anywhere: python3 fuzz/seeds.py).

The byte encoding is the one src/calls.rs, src/calls3.rs (CALLS3) and src/deserialize.rs read: each call is an
opcode (byte % 37), a component choice, then the call's own choices, one byte each unless
noted. The seeds are ordinary sessions (instantiate, initialize, step, read, save, restore)
so the fuzzer starts from the deep states and mutates from there.
"""

import struct
from pathlib import Path

CORPUS = Path(__file__).resolve().parent / "corpus"
MODELS = ("finger", "pid", "thermal")

# slot, name "fuzz", Co-Simulation, right GUID, no resources, logger, callbacks, not visible,
# logging on
def instantiate(slot=0):
    return [3, 0, slot, 3, 2, 3, 5, 1, 1, 0, 1]


def init(slot=0):
    return [35, slot]


def steps(n, slot=0):
    return [36, slot, 0, n - 1]


GET_STATE = [18, 0, 0, 1]
SERIALIZE = [22, 0, 2, 0, 2, 1]
DESERIALIZE = [23, 0, 1, 0, 1, 1, 1]
TERMINATE = [8, 0]
FREE = [4, 0]
RESET = [9, 0]
ENTER = [6, 0]
EXIT = [7, 0]


def set_state(index, slot=0):
    return [19, slot, 2, index]


def get(op):  # 10 GetReal, 11 GetInteger, 12 GetBoolean, 13 GetString: 4 declared vrs
    return [op, 0] + [2, 0, 2, 1, 2, 2, 2, 3] + [4, 2, 1]


def set_real(values):  # 4 declared Real vrs, values from values.rs SPECIAL_REALS by index
    return [14, 0] + sum(([1, v] for v in values), []) + [2, 0, 2, 1, 2, 2, 2, 3] + [4, 2, 1]


def mutate(pos, xor):
    return [34, 0, 1, 0, 0] + list(struct.pack("<I", pos)) + [0, xor, 1] + [1, 1, 1]


CALLS = {
    "session": instantiate() + init() + steps(16) + get(10) + get(11) + get(12) + TERMINATE
    + FREE,
    "save_restore": instantiate() + init() + steps(8) + GET_STATE + SERIALIZE + DESERIALIZE
    + set_state(1) + steps(4) + set_state(0) + RESET,
    "mutated_state": instantiate() + init() + steps(3) + GET_STATE + SERIALIZE
    + mutate(60, 0x40) + set_state(1) + steps(2),
    "init_mode": instantiate() + [5, 0, 1, 17, 0, 1, 0, 1, 20] + ENTER
    + set_real([4, 5, 14, 22]) + get(10) + EXIT + steps(2),
    "two_instances": instantiate(0) + instantiate(1) + init(0) + init(1) + GET_STATE
    + set_state(0, 1) + steps(2, 1) + [20, 1, 2, 0, 1],
    "every_function": sum(([op, 0, 1, 1, 1, 1] for op in range(37)), []),
}

# calls3 (src/calls3.rs): opcode (byte % 24), instance choice, the call's own choices.
def instantiate3(slot=0):  # name "fuzz3", right token, no required vrs, logMessage, logging on
    return [0, 0, slot, 3, 2, 2, 0, 1, 1, 1, 1, 0]


def init3(slot=0):
    return [21, slot]


def steps3(n, slot=0):
    return [23, slot, 0, n - 1]


def get3(op):  # 7 GetFloat64, 8 GetInt32, 9 GetBoolean: 4 declared vrs, nValues = n
    return [op, 0] + [1, 2, 0, 1, 2, 1, 1, 2, 2, 1, 2, 3] + [4, 1, 2, 1]


GET_STATE3 = [14, 0, 0, 1]
SERIALIZE3 = [17, 0, 2, 0, 2, 1]
DESERIALIZE3 = [18, 0, 1, 0, 0, 1]
MUTATED_DESERIALIZE3 = [18, 0, 1, 0, 1, 1, 0] + list(struct.pack("<I", 60)) + [0, 0x40, 1, 1]


def set_state3(index, slot=0):
    return [15, slot, 2, index]


CALLS3 = {
    "session": instantiate3() + init3() + steps3(16) + get3(7) + get3(8) + get3(9) + [5, 0]
    + [1, 0],
    "save_restore": instantiate3() + init3() + steps3(8) + GET_STATE3 + SERIALIZE3
    + DESERIALIZE3 + set_state3(1) + steps3(4) + set_state3(0) + [6, 0],
    "mutated_state": instantiate3() + init3() + steps3(3) + GET_STATE3 + SERIALIZE3
    + MUTATED_DESERIALIZE3 + set_state3(1) + steps3(2),
    "two_instances": instantiate3(0) + instantiate3(1) + init3(0) + init3(1) + GET_STATE3
    + set_state3(0, 1) + steps3(2, 1),
    "every_function": sum(([op, 0, 1, 1, 1, 1, 1] for op in range(24)), []),
}

DESERIALIZE_SEEDS = {
    "instantiated": [0x00],
    "init_mode": [0x11],
    "stepping": [0x02, 10, 0, 0, 0, 0, 0, 0, 0],
    "terminated_fresh": [0x0B, 5],
    "stepping_mutated": [0x32, 20, 1, 60, 0, 0, 0, 2, 4, 2],
    "raw_header": [0x04] + list(b"FMI2SNAP") + list(struct.pack("<IQ", 1, 0)) + [0] * 8,
}


def main():
    for model in MODELS:
        for target, seeds in ((f"calls_{model}", CALLS), (f"deserialize_{model}", DESERIALIZE_SEEDS)):
            d = CORPUS / target
            d.mkdir(parents=True, exist_ok=True)
            for name, data in seeds.items():
                (d / f"seed-{name}").write_bytes(bytes(data))
    d = CORPUS / "calls3_pid"
    d.mkdir(parents=True, exist_ok=True)
    for name, data in CALLS3.items():
        (d / f"seed-{name}").write_bytes(bytes(data))
    total = len(MODELS) * (len(CALLS) + len(DESERIALIZE_SEEDS)) + len(CALLS3)
    print(f"wrote {total} seeds under {CORPUS}")


if __name__ == "__main__":
    main()
