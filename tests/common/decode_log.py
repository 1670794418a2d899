#!/usr/bin/python3
"""Decode a candump -l log with python-can and canmatrix, independently of
our C decoder: prints one CSV row per signal, `frame,id,signal,value`, with
the physical value exactly as canmatrix computes it from the DBC."""
import logging
import sys
import warnings

# canmatrix announces each optional format it lacks at import: not our news.
logging.basicConfig(level=logging.ERROR)

import can  # noqa: E402
import canmatrix.formats  # noqa: E402


def main(dbc_path, log_path):
    warnings.simplefilter("ignore")
    db = canmatrix.formats.loadp_flat(dbc_path)
    print("frame,id,signal,value")
    for index, msg in enumerate(can.CanutilsLogReader(log_path)):
        frame = db.frame_by_id(canmatrix.ArbitrationId(msg.arbitration_id))
        if frame is None:
            sys.exit("decode_log: frame %d: ID 0x%X is not in the DBC" % (index, msg.arbitration_id))
        for name, signal in frame.decode(bytes(msg.data)).items():
            print("%d,%d,%s,%s" % (index, msg.arbitration_id, name, signal.phys_value))


if __name__ == "__main__":
    if len(sys.argv) != 3:
        sys.exit("usage: decode_log.py DBC LOG")
    main(sys.argv[1], sys.argv[2])
