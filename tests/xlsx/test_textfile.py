"""One reader for the text files a user gives (xlsx/textfile.py): the same rules for a thrust
curve, a config, a weights file and a roster, each refusal one line naming the file."""

from __future__ import annotations

import pytest

from rocketsheet.errors import MotorFileError, PresetError, RosterError, RubricError
from rocketsheet.xlsx.textfile import KINDS, read_text

ERRORS = {"motor": MotorFileError, "config": PresetError, "weights": RubricError,
          "roster": RosterError}


@pytest.mark.parametrize("kind", sorted(KINDS))
def test_utf8_with_or_without_a_byte_order_mark(tmp_path, kind):
    f = tmp_path / "f.txt"
    f.write_bytes("a = \"Müller\"\n".encode("utf-8"))
    assert read_text(f, kind) == 'a = "Müller"\n'
    f.write_bytes(b"\xef\xbb\xbf" + "a = \"Müller\"\n".encode("utf-8"))   # Excel's CSV UTF-8
    assert read_text(f, kind) == 'a = "Müller"\n'


@pytest.mark.parametrize("kind", sorted(KINDS))
def test_refusals_are_one_line_naming_the_file(tmp_path, kind):
    error = ERRORS[kind]
    missing = tmp_path / "missing.txt"
    with pytest.raises(error, match=r"cannot read .*missing\.txt: No such file"):
        read_text(missing, kind)
    with pytest.raises(error, match="is a folder"):
        read_text(tmp_path, kind)
    binary = tmp_path / "bin.txt"
    binary.write_bytes(b"a\0b")
    with pytest.raises(error, match=r"bin\.txt is not a text file"):
        read_text(binary, kind)
    big = tmp_path / "big.txt"
    big.write_bytes(b"x" * (KINDS[kind].max_bytes + 1))
    with pytest.raises(error, match=r"big\.txt is too large"):
        read_text(big, kind)
    for e in (error,):
        try:
            read_text(big, kind)
        except e as caught:
            assert "\n" not in str(caught)


def test_only_a_thrust_curve_may_be_latin_1(tmp_path):
    f = tmp_path / "old.eng"
    f.write_bytes("; Müller\n".encode("latin-1"))
    assert read_text(f, "motor") == "; Müller\n"
    with pytest.raises(RosterError, match=r"not UTF-8 text \(save it as CSV UTF-8\)"):
        read_text(f, "roster")
    with pytest.raises(PresetError, match="not UTF-8 text"):
        read_text(f, "config")
