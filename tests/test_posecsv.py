"""``pose.csv``: the contract's columns, empty fields where no pose is known, never NaN."""

import math

import pytest

from gaitrs import InvalidInputError, Pose
from gaitrs.posecsv import PoseRow, read_pose_csv, write_pose_csv


def test_rows_round_trip_with_empty_fields_for_missing_poses(tmp_path):
    path = tmp_path / "pose.csv"
    rows = [PoseRow(0, 0.0, Pose(x=1.5, y=2.25, knee_r=40.125), 0.125, "tracked"),
            PoseRow(1, 0.04, None, None, "no person")]
    write_pose_csv(path, rows)
    lines = path.read_text().splitlines()
    assert lines[2] == "1,0.040000,,,,,,,,,,,,,,no person"
    back = read_pose_csv(path)
    assert back[0].pose == rows[0].pose and back[0].pef == 0.125 and back[1].pose is None


def test_a_non_finite_number_is_never_written(tmp_path):
    path = tmp_path / "pose.csv"
    with pytest.raises(InvalidInputError, match="non-finite"):
        write_pose_csv(path, [PoseRow(0, 0.0, Pose(1, 2), 0.5, "tracked"), PoseRow(1, 0.04, Pose(1, 2), math.nan, "x")])
    assert not path.exists()
    assert list(tmp_path.iterdir()) == []


def test_a_file_that_is_not_a_pose_csv_is_refused(tmp_path):
    path = tmp_path / "other.csv"
    path.write_text("a,b\n1,2\n")
    with pytest.raises(InvalidInputError, match="not a pose.csv"):
        read_pose_csv(path)
