"""The scenario files shipped with HERACLEs, found through importlib.resources."""

from importlib.resources import files


def names() -> tuple[str, ...]:
    """Names of the shipped scenarios (file names without ``.yaml``), sorted."""
    return tuple(
        sorted(
            entry.name.removesuffix(".yaml")
            for entry in files(__name__).iterdir()
            if entry.name.endswith(".yaml")
        )
    )


def text(name: str) -> str:
    """The YAML text of the shipped scenario ``name``."""
    return files(__name__).joinpath(f"{name}.yaml").read_text(encoding="utf-8")
