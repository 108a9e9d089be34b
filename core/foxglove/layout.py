"""The Foxglove layout for a session's channels, committed as ``docs/foxglove-layout.json``:
the 3D scene with the map, beside the mission's state over time and the prediction set, the
sub-task and Sigma_unc as raw messages.

``python -m core.foxglove.layout > docs/foxglove-layout.json`` writes it anew; a test keeps the
committed file equal to :func:`session_layout`.
"""

from __future__ import annotations

import json

import foxglove.layouts as fl

from core.foxglove.scene import ROBOT, WORLD


def session_layout() -> fl.Layout:
    """A 3D panel (scene, map coloured as the snapshots, the robot's path), and beside it
    the DFA state, pi_next and help over time, the last prediction set, sub-task and
    Sigma_unc."""
    scene = fl.ThreeDeePanel(
        title="World",
        config=fl.ThreeDeeConfig(
            fixed_frame=WORLD,
            follow_tf=WORLD,
            follow_mode="follow-none",
            topics={
                "/scene": fl.BaseRendererSceneUpdateTopicSettings(visible=True),
                "/map": fl.BaseRendererGridTopicSettings(
                    visible=True, color_mode="rgba-fields", draw_behind=True
                ),
                "/robot/pose": fl.BaseRendererPoseTopicSettings(visible=False),
                "/robot/path": fl.BaseRendererPosesTopicSettings(
                    visible=True, type="line", line_width=0.08, gradient=("#1a9850ff", "#1a9850ff")
                ),
            },
            transforms={ROBOT: fl.BaseRendererLayerSettingsTransform(visible=True)},
        ),
    )
    states = fl.StateTransitionsPanel(
        title="Mission state",
        config=fl.StateTransitionsConfig(
            paths=[
                fl.StateTransitionsSeries(value="/mission/dfa.state", label="DFA state"),
                fl.StateTransitionsSeries(value="/mission/subtask.pi_next", label="pi_next"),
                fl.StateTransitionsSeries(value="/mission/help.kind", label="help"),
            ],
        ),
    )
    prediction_set = fl.RawMessagesPanel(
        title="Prediction set",
        config=fl.RawMessagesConfig(topic_path="/mission/prediction_set", expansion="all"),
    )
    subtask = fl.RawMessagesPanel(
        title="Sub-task, Sigma_unsafe",
        config=fl.RawMessagesConfig(topic_path="/mission/subtask", expansion="all"),
    )
    unc = fl.RawMessagesPanel(
        title="Sigma_unc",
        config=fl.RawMessagesConfig(topic_path="/mission/unc", expansion="all"),
    )
    side = fl.SplitContainer(
        direction="column",
        items=[
            fl.SplitItem(proportion=1, content=states),
            fl.SplitItem(proportion=2, content=prediction_set),
            fl.SplitItem(proportion=1, content=subtask),
            fl.SplitItem(proportion=1, content=unc),
        ],
    )
    return fl.Layout(
        content=fl.SplitContainer(
            direction="row",
            items=[
                fl.SplitItem(proportion=3, content=scene),
                fl.SplitItem(proportion=2, content=side),
            ],
        )
    )


def layout_json() -> str:
    """:func:`session_layout` as the JSON a Foxglove layout file holds, indented."""
    return json.dumps(json.loads(session_layout().to_json()), indent=2) + "\n"


if __name__ == "__main__":
    print(layout_json(), end="")
