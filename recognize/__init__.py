"""slipkit recognition: from a tong recording to a constraint model.

    from recognize import read_recording, recognize
    result = recognize(read_recording("door.csv")).result

See :mod:`recognize.recognizer` for the method (the paper's four steps) and
``docs/architecture.md`` for the result's keys. Names load on first use, so
``import recognize`` alone is cheap.
"""

from slipkit.core.lazy import lazy_attributes

_EXPORTS = {
    "RecognizeError": "recognize.exceptions",
    "Recognition": "recognize.recognizer",
    "recognize": "recognize.recognizer",
    "Recording": "recognize.readers.recording",
    "read_recording": "recognize.readers.recording",
    "recording_from_columns": "recognize.readers.recording",
    "Settings": "recognize.settings",
}


__getattr__, __dir__ = lazy_attributes(__name__, _EXPORTS)
