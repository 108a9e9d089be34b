"""The robot's depth camera: pybullet's TinyRenderer image turned into world-frame points.

The camera sits on the robot's mast at a fixed height, looks along the robot's heading
(or any yaw the robot turns it to) and may be pitched down to see the floor nearby. A scan
keeps, for every pixel, the world point the ray hit (or the point at the far limit when it
hit nothing) and the pybullet body it hit, so the map can tell obstacles from the robot's
own body and the semantic objects whose places it already knows.
"""

from __future__ import annotations

import math
from dataclasses import dataclass
from typing import Any

import numpy as np
import numpy.typing as npt

FloatArray = npt.NDArray[np.float64]

NO_BODY = -1
"""The segmentation value of a pixel whose ray hit nothing."""


@dataclass(frozen=True)
class CameraSpec:
    """Intrinsics and mounting of the depth camera.

    ``fov_deg`` is the vertical field of view; ``mount_height`` is the optical centre above
    the floor, ``forward_offset`` ahead of the robot's centre (outside its body); ``pitch_deg``
    tilts the view down (negative) or up; depth beyond ``far`` is treated as "nothing there".
    """

    width: int = 128
    height: int = 96
    fov_deg: float = 70.0
    near: float = 0.05
    far: float = 6.0
    mount_height: float = 0.6
    pitch_deg: float = -12.0
    forward_offset: float = 0.0

    def __post_init__(self) -> None:
        if self.width <= 0 or self.height <= 0:
            raise ValueError("the camera image needs a positive width and height")
        if not 0.0 < self.near < self.far:
            raise ValueError("the camera needs 0 < near < far")
        if not 0.0 < self.fov_deg < 180.0:
            raise ValueError("the camera's field of view must be between 0 and 180 degrees")

    @property
    def aspect(self) -> float:
        """Width over height."""
        return self.width / self.height

    @property
    def horizontal_fov_deg(self) -> float:
        """The horizontal field of view implied by the vertical one and the aspect."""
        half = math.atan(math.tan(math.radians(self.fov_deg) / 2) * self.aspect)
        return math.degrees(2 * half)


@dataclass(frozen=True)
class CameraPose:
    """Where the camera is and where it looks: optical centre and unit frame axes (world)."""

    eye: FloatArray
    forward: FloatArray
    up: FloatArray

    @property
    def right(self) -> FloatArray:
        """The image's +x axis in the world frame."""
        return np.cross(self.forward, self.up)


def mounted_pose(x: float, y: float, yaw: float, spec: CameraSpec) -> CameraPose:
    """The camera pose of a robot at ``(x, y)`` looking along ``yaw`` (radians)."""
    pitch = math.radians(spec.pitch_deg)
    forward = np.array(
        [math.cos(yaw) * math.cos(pitch), math.sin(yaw) * math.cos(pitch), math.sin(pitch)]
    )
    up = np.array(
        [-math.cos(yaw) * math.sin(pitch), -math.sin(yaw) * math.sin(pitch), math.cos(pitch)]
    )
    eye = np.array(
        [
            x + spec.forward_offset * math.cos(yaw),
            y + spec.forward_offset * math.sin(yaw),
            spec.mount_height,
        ]
    )
    return CameraPose(eye, forward, up)


@dataclass(frozen=True, eq=False)
class DepthScan:
    """One depth image back-projected to the world.

    ``points`` is ``(height * width, 3)`` in row-major pixel order; ``hit`` says which rays
    hit something within range (the others end at ``far``); ``body`` is the pybullet body id
    each ray hit (``NO_BODY`` for none).
    """

    origin: FloatArray
    points: FloatArray
    hit: npt.NDArray[np.bool_]
    body: npt.NDArray[np.int32]


def linearize_depth(buffer: FloatArray, near: float, far: float) -> FloatArray:
    """Metric depth along the optical axis from an OpenGL depth buffer in [0, 1]."""
    return far * near / (far - (far - near) * buffer)


def ray_directions(spec: CameraSpec, pose: CameraPose) -> FloatArray:
    """Per pixel, the world direction of the ray scaled so that its optical-axis part is 1.

    Multiplying by the metric depth of a pixel gives the offset of its point from the eye.
    """
    tan_y = math.tan(math.radians(spec.fov_deg) / 2)
    tan_x = tan_y * spec.aspect
    u = (2.0 * np.arange(spec.width) + 1.0) / spec.width - 1.0
    v = 1.0 - (2.0 * np.arange(spec.height) + 1.0) / spec.height
    grid_x = np.broadcast_to(u * tan_x, (spec.height, spec.width)).reshape(-1, 1)
    grid_y = np.broadcast_to((v * tan_y)[:, None], (spec.height, spec.width)).reshape(-1, 1)
    return pose.forward + grid_x * pose.right + grid_y * pose.up


def back_project(depth: FloatArray, spec: CameraSpec, pose: CameraPose) -> FloatArray:
    """World points of a ``(height, width)`` metric depth image seen from ``pose``."""
    return pose.eye + ray_directions(spec, pose) * depth.reshape(-1, 1)


def view_matrices(spec: CameraSpec, pose: CameraPose, client: Any) -> tuple[Any, Any]:
    """pybullet's view and projection matrices for ``pose``."""
    view = client.computeViewMatrix(
        cameraEyePosition=pose.eye.tolist(),
        cameraTargetPosition=(pose.eye + pose.forward).tolist(),
        cameraUpVector=pose.up.tolist(),
    )
    projection = client.computeProjectionMatrixFOV(
        fov=spec.fov_deg, aspect=spec.aspect, nearVal=spec.near, farVal=spec.far
    )
    return view, projection


def capture(spec: CameraSpec, pose: CameraPose, client: Any) -> DepthScan:
    """Render a depth image with TinyRenderer through ``client`` and back-project it.

    ``client`` is a ``pybullet_utils.bullet_client.BulletClient`` (or anything with the
    same methods) bound to the world's physics server.
    """
    view, projection = view_matrices(spec, pose, client)
    _, _, _, depth_buffer, segmentation = client.getCameraImage(
        spec.width,
        spec.height,
        viewMatrix=view,
        projectionMatrix=projection,
        renderer=client.ER_TINY_RENDERER,
    )
    buffer = np.asarray(depth_buffer, dtype=np.float64).reshape(spec.height, spec.width)
    depth = linearize_depth(buffer, spec.near, spec.far)
    body = np.asarray(segmentation, dtype=np.int32).reshape(-1)
    hit = (body != NO_BODY) & (depth.reshape(-1) < spec.far * 0.999)
    depth = np.where(hit.reshape(depth.shape), depth, spec.far)
    return DepthScan(pose.eye, back_project(depth, spec, pose), hit, body)
