"""The arguments and options several commands share, defined once.

Every command module takes its shared options from here, and none from another command's
module. Importing it must stay cheap (each command's ``--help`` imports it): the planners are
named through the registry, which loads no model stack, and the model is only named here,
loaded by the commands (:func:`local_backend` imports its back end when called).
"""

from __future__ import annotations

from typing import TYPE_CHECKING, Annotated

import typer
from typer._types import TyperChoice

import scenarios
from core.errors import UserError
from core.planners import PLANNERS

if TYPE_CHECKING:
    from core.llm.transformers_backend import TransformersBackend

SHIPPED_SCENARIOS = ", ".join(scenarios.names())
"""The names of the shipped scenarios, as help texts list them."""

ScenarioArgument = Annotated[
    str,
    typer.Argument(
        help=f"A scenario YAML file, or a shipped scenario's name ({SHIPPED_SCENARIOS})."
    ),
]
ModelOption = Annotated[
    str | None,
    typer.Option(
        "--model",
        help="embedded (the default: SmolLM2-135M-Instruct with the adapter trained for this "
        "job), embedded-base (pre-trained, as in the paper), an adapter directory, a local "
        "model directory or .gguf file, or an OpenAI-compatible server URL ending in /v1.",
    ),
]
LocalModelOption = Annotated[
    str | None,
    typer.Option(
        "--model",
        help="A local model (default: embedded, adapted; embedded-base: pre-trained; an "
        "adapter directory, a model directory or .gguf file).",
    ),
]
ServerModelOption = Annotated[
    str, typer.Option("--server-model", help="Model id to ask an OpenAI-compatible server for.")
]
DtypeOption = Annotated[
    str,
    typer.Option(
        "--dtype",
        help="What a local model computes in: auto (the default: bfloat16 where the CPU runs "
        "it natively, else float32), float32 (the reference) or bfloat16 (about twice as "
        "fast on CPUs with AMX or AVX-512 bf16). Calibrations ship in both.",
    ),
]
ThreadsOption = Annotated[int | None, typer.Option("--threads", min=1, help="Torch CPU threads.")]
AlphaOption = Annotated[
    float, typer.Option("--alpha", help="1 - alpha is the mission success rate to reach.")
]
MAX_CALIBRATION_MISSIONS = 10_000
"""The largest --m: the paper calibrates on 20 missions; 10,000 take hours to score."""
MOption = Annotated[
    int,
    typer.Option("--m", min=1, max=MAX_CALIBRATION_MISSIONS, help="Calibration missions M."),
]
PlannerOption = Annotated[str, typer.Option("--planner", click_type=TyperChoice(list(PLANNERS)))]
"""The registered scoring planners (:mod:`core.planners`), as typer's own choice type, whose
errors typer reports (typer is pinned below 0.29 in pyproject.toml)."""
PadOption = Annotated[
    bool,
    typer.Option(
        "--pad-to-horizon",
        help="The paper's exact runs: each sub-task takes its T steps, idling after its goal "
        "(default: a sub-task ends at its goal, the mission when the DFA accepts).",
    ),
]


def local_backend(model: str | None, threads: int | None, dtype: str) -> TransformersBackend:
    """The local model ``model`` names (see :data:`LocalModelOption`); a server URL is
    refused."""
    from core.llm.choice import backend_for
    from core.llm.transformers_backend import TransformersBackend

    backend = backend_for(model, threads=threads, dtype=dtype)
    if not isinstance(backend, TransformersBackend):
        raise UserError(
            f"{model} is a server; this command runs a local model. Pass --model with a local "
            "model (embedded, embedded-base, an adapter, a model directory or .gguf file)."
        )
    return backend
