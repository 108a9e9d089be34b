"""Training the scoring model for this job: LoRA adapters on the embedded base model.

:mod:`core.finetune.rooms` generates rooms, :mod:`core.finetune.data` the walks along their
ground-truth plans as :mod:`core.finetune.recipe` says, :mod:`core.finetune.split` keeps
evaluation missions out, and :mod:`core.finetune.train` trains (as
:mod:`core.finetune.settings` says) and writes the adapter with its manifest. The trained
adapter ships in :mod:`core.llm.adapted` and is loaded by the transformers back end.
"""
