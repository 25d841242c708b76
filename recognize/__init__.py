"""slipkit recognition: from a tong recording to a constraint model.

    from recognize import read_recording, recognize
    result = recognize(read_recording("door.csv")).result

See ``recognize.recognizer`` for the method (the paper's four steps) and
``docs/architecture.md`` for the result's keys.
"""

from recognize.exceptions import RecognizeError, SlipkitError
from recognize.recognizer import Recognition, recognize
from recognize.recording import Recording, read_recording, recording_from_columns
from recognize.settings import Settings

__all__ = ["Recognition", "RecognizeError", "Recording", "Settings", "SlipkitError", "read_recording",
           "recognize", "recording_from_columns"]
