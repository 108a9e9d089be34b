"""The depth camera: depth linearisation, back-projection geometry, and a real render."""

from __future__ import annotations

import math
from collections.abc import Iterator
from typing import Any

import numpy as np
import pytest
from hypothesis import given
from hypothesis import strategies as st

from core.simulation.camera import (
    NO_BODY,
    CameraSpec,
    back_project,
    capture,
    linearize_depth,
    mounted_pose,
)
from core.simulation.quiet import native_output_captured

SPEC = CameraSpec()


def test_depth_buffer_ends_map_to_the_clip_planes() -> None:
    depth = linearize_depth(np.array([0.0, 1.0]), 0.05, 6.0)
    assert depth == pytest.approx([0.05, 6.0])


def test_linearised_depth_grows_with_the_buffer_value() -> None:
    depth = linearize_depth(np.linspace(0.0, 1.0, 50), 0.05, 6.0)
    assert np.all(np.diff(depth) > 0)


def test_bad_camera_specs_are_rejected() -> None:
    with pytest.raises(ValueError, match="near < far"):
        CameraSpec(near=1.0, far=0.5)
    with pytest.raises(ValueError, match="width and height"):
        CameraSpec(width=0)


def test_the_camera_frame_is_orthonormal_and_looks_along_the_yaw() -> None:
    pose = mounted_pose(1.0, 2.0, math.pi / 2, SPEC)
    frame = np.stack([pose.forward, pose.up, pose.right])
    assert frame @ frame.T == pytest.approx(np.eye(3))
    assert pose.forward[1] > 0.9
    assert pose.forward[2] < 0
    assert pose.eye == pytest.approx([1.0, 2.0, SPEC.mount_height])


@given(
    x=st.floats(-10, 10),
    y=st.floats(-10, 10),
    yaw=st.floats(-math.pi, math.pi),
    depth=st.floats(0.1, 5.0),
)
def test_back_projected_points_lie_at_their_depth_along_the_optical_axis(
    x: float, y: float, yaw: float, depth: float
) -> None:
    pose = mounted_pose(x, y, yaw, SPEC)
    image = np.full((SPEC.height, SPEC.width), depth)
    points = back_project(image, SPEC, pose)
    along = (points - pose.eye) @ pose.forward
    np.testing.assert_allclose(along, depth, rtol=1e-9)


def test_image_corners_span_the_field_of_view() -> None:
    spec = CameraSpec(pitch_deg=0.0)
    pose = mounted_pose(0.0, 0.0, 0.0, spec)
    points = back_project(np.ones((spec.height, spec.width)), spec, pose)
    top_left, bottom_right = points[0], points[-1]
    half_h = math.degrees(math.atan2(top_left[2] - pose.eye[2], 1.0))
    half_w = math.degrees(math.atan2(top_left[1], 1.0))
    assert half_h == pytest.approx(spec.fov_deg / 2, abs=1.0)
    assert half_w == pytest.approx(spec.horizontal_fov_deg / 2, abs=1.0)
    assert bottom_right[1] < 0 < top_left[1]


@pytest.fixture
def client() -> Iterator[Any]:
    with native_output_captured():
        import pybullet
        from pybullet_utils.bullet_client import BulletClient

        bullet = BulletClient(connection_mode=pybullet.DIRECT)
    yield bullet
    bullet.disconnect()


def _box(client: Any, half: list[float], position: list[float]) -> int:
    import pybullet

    collision = client.createCollisionShape(pybullet.GEOM_BOX, halfExtents=half)
    visual = client.createVisualShape(pybullet.GEOM_BOX, halfExtents=half)
    return int(client.createMultiBody(0, collision, visual, basePosition=position))


def test_a_rendered_box_lands_where_it_stands(client: Any) -> None:
    floor = _box(client, [10, 10, 0.01], [0, 0, -0.01])
    box = _box(client, [0.5, 0.5, 0.5], [3.0, 0.0, 0.5])
    scan = capture(SPEC, mounted_pose(0.0, 0.0, 0.0, SPEC), client)
    on_box = scan.points[scan.body == box]
    on_floor = scan.points[scan.body == floor]
    assert len(on_box) > 100
    np.testing.assert_allclose(on_box[:, 0], 2.5, atol=0.02)
    assert np.all(np.abs(on_box[:, 1]) <= 0.52)
    assert np.abs(on_floor[:, 2]).max() < 0.08
    assert scan.hit[scan.body != NO_BODY].all()
    assert not scan.hit[scan.body == NO_BODY].any()
