"""Back end 1: a local causal language model run by transformers on torch.

The default is the embedded SmolLM2 GGUF file (:mod:`core.llm.embedded`); ``model_path`` may
be any local Hugging Face model directory or GGUF file. Such a model is known by a digest of
its files (:func:`model_digest`), not by its path, so one changed in place no longer matches
the calibrations, caches and logs made with it before. An ``adapter`` (:mod:`core.llm.adapter`)
is merged into the weights after loading; the model's name then carries the adapter's digest
and :attr:`TransformersBackend.templates` names the templates it was trained with. Nothing is
fetched from the hub: the process runs with ``HF_HUB_OFFLINE=1`` and every load is
``local_files_only``. It runs on CUDA when torch sees a GPU and on the CPU otherwise.

Cached sessions keep the key/value cache of the prompt so far. Scoring a decision forwards
the options' tokens once, in a single packed pass over a token trie: options that share a
first few tokens ("pick up the ...") share those positions, every position attends to the
whole cached prompt and to its own ancestors in the trie only (a 4-D attention mask) and has
the position id it would have in ``prompt + option``. So the pass computes exactly what one
full forward per option computes, with each prompt token encoded once per sub-task and each
shared option prefix once per decision.

Across sessions, the backend keeps the cache of the last prompt a session started from: a new
session begins from a copy of it cut to the tokens the two prompts share. Every prompt of a
scenario opens with the same system text and environment, so a sub-task's first decision
encodes only what follows them. The cache is shared in whole paragraphs: an opening prompt is
encoded paragraph by paragraph (up to each token that holds a blank line), each in a pass of
its own, then the rest with the option trie, so the pieces a prompt is encoded in depend on
the prompt alone, never on what the process scored before. That matters: a cache encoded in
other pieces moves bfloat16 option probabilities by up to 0.03 (float32's by 3e-6), and a
calibration, a replay or a resumed run must repeat the scores of the run it checks.
"""

from __future__ import annotations

import contextlib
import copy
import hashlib
import io
import os
import shutil
import time
import warnings
from collections.abc import Sequence
from dataclasses import dataclass
from pathlib import Path
from typing import Any

import torch

from core.bounded_read import check_regular, digest_into
from core.errors import Setting, UserError
from core.llm import adapter as lora
from core.llm import dtype as dtypes
from core.llm import embedded, packed_linear, weights_cache
from core.llm.backend import ScoringBackend, ScoringSession

MAX_WEIGHTS_BYTES = 1 << 40
"""The largest file of a local model (a weights shard, a GGUF file): 1 TiB."""
MAX_METADATA_BYTES = 256 * 1024 * 1024
"""The largest config, tokenizer or vocabulary file (``*.json``, ``*.txt``, ``*.model``) of a
local model; the largest tokenizers are tens of megabytes."""
_METADATA = (".json", ".txt", ".model")
_MODEL_ADVICE = (
    "Choose as the model a local Hugging Face model directory (config.json and weights) or a "
    ".gguf file."
)


def check_model_files(path: Path) -> None:
    """Refuse a model path, or a file of a model directory, that transformers could not
    read in bounded time and memory: a FIFO, a device, a socket, or a file past its size
    limit (:mod:`core.bounded_read`). Nothing is read."""
    if not path.exists():
        return
    for item in sorted(path.iterdir()) if path.is_dir() else [path]:
        if item.is_dir():
            continue
        metadata = item.suffix in _METADATA
        check_regular(
            item,
            "model file",
            MAX_METADATA_BYTES if metadata else MAX_WEIGHTS_BYTES,
            _MODEL_ADVICE,
            settings=[Setting.MODEL],
        )


_IDENTITY = (*_METADATA, ".safetensors", ".bin", ".gguf", ".pt", ".pth")
"""The files of a model directory its digest covers: weights, config and tokenizer (a
README or a licence changes no score)."""


def model_digest(path: Path) -> str:
    """SHA-256 over a local model: a GGUF file, or the weights, config and tokenizer files of a
    model directory (each named, then streamed in chunks; every file within the size limits
    of :func:`check_model_files`). It reads every byte: about a second a gigabyte, once per
    back end, before the model loads."""
    check_model_files(path)
    if path.is_dir():
        files = sorted(f for f in path.iterdir() if f.is_file() and f.suffix in _IDENTITY)
    elif path.exists():
        files = [path]
    else:
        raise UserError(f"The model path {path} does not exist. {_MODEL_ADVICE}", [Setting.MODEL])
    hashed = hashlib.sha256()
    for item in files:
        limit = MAX_METADATA_BYTES if item.suffix in _METADATA else MAX_WEIGHTS_BYTES
        hashed.update(item.name.encode() + b"\0")
        digest_into(hashed, item, "model file", limit, _MODEL_ADVICE, settings=[Setting.MODEL])
        hashed.update(b"\0")
    return hashed.hexdigest()


@dataclass(frozen=True)
class TokenLogprob:
    """One token of a text: its characters, where they start, and log P(token | tokens before).

    ``logprob`` is ``None`` for the first token, which has no context.
    """

    text: str
    offset: int
    logprob: float | None


def common_prefix_length(left: Sequence[int], right: Sequence[int]) -> int:
    """Number of leading tokens two token sequences share."""
    count = 0
    for a, b in zip(left, right, strict=False):
        if a != b:
            break
        count += 1
    return count


def default_threads() -> int:
    """torch's CPU threads unless told otherwise: ``OMP_NUM_THREADS`` when set, else one core
    fewer than the machine has (at least one). torch's own default, every core, left the
    console's calibration waiting on a core the console itself, the world or another process
    held: on a 2-core machine three missions took 175-254 s against 15-20 s with one thread
    (docs/benchmarks/scoring.md)."""
    told = os.environ.get("OMP_NUM_THREADS", "")
    if told.isdigit() and int(told) > 0:
        return int(told)
    return max(1, (os.cpu_count() or 1) - 1)


class TransformersBackend(ScoringBackend):
    """A local model scored with transformers; see the module docstring."""

    def __init__(
        self,
        model_path: Path | None = None,
        *,
        device: str | None = None,
        threads: int | None = None,
        cache_root: Path | None = None,
        adapter: Path | None = None,
        dtype: str = dtypes.REFERENCE,
        pack_weights: bool = True,
    ) -> None:
        """Remember what to load; nothing is read until :meth:`load`.

        ``model_path`` is ``None`` for the embedded model. ``device`` defaults to ``"cuda"``
        when available, else ``"cpu"``; ``threads`` sets torch's CPU threads (default:
        :func:`default_threads`); ``cache_root``
        overrides where dequantised GGUF weights are kept; ``adapter`` is a LoRA adapter
        directory to merge into the weights; ``dtype`` is what the model computes in
        (:mod:`core.llm.dtype`; ``auto`` is resolved here). ``pack_weights`` lays bfloat16
        weights out once for oneDNN on the CPU (:mod:`core.llm.packed_linear`; same scores,
        a fraction of the time).
        """
        self._path = model_path
        self._adapter = adapter
        self._dtype = dtypes.resolved(dtype)
        self._pack = pack_weights
        self._name: str | None = None
        self._device_name = device
        self._threads = threads
        self._cache_root = cache_root
        self._model: Any = None
        self._tokenizer: Any = None
        self._device = torch.device("cpu")
        self._load_seconds: float | None = None
        self._origin = ""
        self._opening: tuple[list[int], Any] | None = None
        """The paragraphs of the last prompt a session started from, and their key/value cache."""
        self._token_text: dict[int, str] = {}
        """The text of each token met in an opening prompt, to find its paragraphs."""

    @property
    def base_model(self) -> str:
        """The embedded model's name, or the given model's file or folder name with the digest
        of its files (:func:`model_digest`; a path where nothing is, as it is), without the
        adapter."""
        if self._path is None:
            return embedded.NAME
        if not self._path.exists():
            return str(self._path)  # nothing to know it by: loading it is refused
        return f"{self._path.name} (digest {model_digest(self._path)[:16]})"

    @property
    def model(self) -> str:
        """The base model's name, the adapter's digest when there is one, and the dtype when
        it is not float32 (so scores of one dtype never pass for another's)."""
        if self._name is None:
            name = self.base_model
            if self._adapter is not None:
                name = lora.model_name(name, self._adapter)
            self._name = name if self._dtype == dtypes.REFERENCE else f"{name} ({self._dtype})"
        return self._name

    @property
    def dtype(self) -> dtypes.Dtype:
        """What the model computes in."""
        return self._dtype

    @property
    def templates(self) -> Path | None:
        """The adapter's templates; without an adapter, the shipped ones (None)."""
        return None if self._adapter is None else self._adapter / lora.TEMPLATES

    def base_fingerprint(self) -> str:
        """A digest of the base model's weights file (size, head and tail)."""
        path = embedded.embedded_model_path() if self._path is None else self._path
        check_model_files(path)
        if path.is_dir():
            files = sorted(path.glob("*.safetensors")) or sorted(path.glob("*.bin"))
            return "+".join(weights_cache.gguf_fingerprint(f) for f in files) or "no-weights"
        return weights_cache.gguf_fingerprint(path)

    @property
    def load_seconds(self) -> float | None:
        """Seconds the load took, or ``None`` before loading."""
        return self._load_seconds

    @property
    def origin(self) -> str:
        """Where the weights came from: ``"gguf"``, ``"cache"`` or ``"directory"``."""
        return self._origin

    @property
    def device(self) -> str:
        """The torch device the model runs on."""
        return str(self._device)

    @property
    def context_length(self) -> int:
        """The most tokens the loaded model reads at once (its position embeddings)."""
        self._require_loaded()
        return int(self._model.config.max_position_embeddings)

    def load(self) -> None:
        """Read the weights and tokenizer (from the safetensors cache when it has them)."""
        if self._model is not None:
            return
        start = time.perf_counter()
        path = embedded.embedded_model_path() if self._path is None else self._path
        os.environ["HF_HUB_OFFLINE"] = "1"
        os.environ.setdefault("TRANSFORMERS_VERBOSITY", "error")
        torch.set_num_threads(self._threads or default_threads())
        self._device = torch.device(
            self._device_name or ("cuda" if torch.cuda.is_available() else "cpu")
        )
        check_model_files(path)
        if path.is_file() and path.suffix == ".gguf":
            model, tokenizer = self._load_gguf(path)
        elif path.is_dir():
            if not (path / "config.json").is_file():
                raise UserError(
                    f"The model directory {path} has no config.json. {_MODEL_ADVICE}",
                    [Setting.MODEL],
                )
            model, tokenizer = _load_pretrained(path, {}, self._device)
            self._origin = "directory"
        else:
            raise UserError(
                f"The model path {path} is neither a .gguf file nor a directory. {_MODEL_ADVICE}",
                [Setting.MODEL],
            )
        if self._adapter is not None:
            lora.merge(model, self._adapter, self.base_fingerprint())
        if self._dtype != dtypes.REFERENCE:
            model = model.to(getattr(torch, self._dtype))
        if (
            self._pack
            and self._dtype == "bfloat16"
            and self._device.type == "cpu"
            and packed_linear.available()
        ):
            packed_linear.pack_linears(model)
        model.eval()
        self._model, self._tokenizer = model, tokenizer
        self._load_seconds = time.perf_counter() - start

    def _load_gguf(self, path: Path) -> tuple[Any, Any]:
        """The GGUF model from its cache entry, or dequantised into a new entry; a damaged
        entry is rebuilt, with a warning that says what was wrong."""
        from safetensors import SafetensorError

        entry = weights_cache.entry_for(path, self._cache_root)
        weights_cache.remove_stale_staging(entry.parent)
        if weights_cache.is_complete(entry):
            problem = weights_cache.damage(entry)
            if problem is None:
                try:
                    self._origin = "cache"
                    return _load_pretrained(entry, {}, self._device)
                except (UserError, SafetensorError, RuntimeError) as error:
                    problem = f"it does not load: {' '.join(str(error).split())[:200]}"
            warnings.warn(
                f"The cached weights in {entry} are damaged ({problem}); rebuilding them "
                f"from {path}.",
                weights_cache.DamagedCacheWarning,
                stacklevel=3,
            )
        self._origin = "gguf"
        model, tokenizer = _load_pretrained(path.parent, {"gguf_file": path.name}, self._device)
        _save_entry(entry, model, tokenizer)
        if weights_cache.is_complete(entry) and weights_cache.damage(entry) is None:
            # Scores must not depend on which start built the entry: the model as read back
            # from the cache scores about 1e-3 apart from the one transformers dequantised,
            # which would fail a replay made on the other (beyond its 1e-4 tolerance).
            return _load_pretrained(entry, {}, self._device)
        return model, tokenizer

    def open_session(self, prompt: str, *, cached: bool = True) -> ScoringSession:
        """A cached session (default) or the naive reference session on ``prompt``."""
        if not prompt:
            raise UserError("The prompt is empty; scoring needs some context before the options.")
        if cached:
            return _CachedSession(self, prompt)
        return _NaiveSession(self, prompt)

    def loaded(self) -> tuple[Any, Any]:
        """The loaded transformers model and tokenizer, for training on them."""
        self._require_loaded()
        return self._model, self._tokenizer

    def encode(self, text: str) -> list[int]:
        """Token ids of ``text`` as the model sees it (with its special tokens, if any)."""
        self._require_loaded()
        ids: list[int] = self._tokenizer(text)["input_ids"]
        return ids

    def continuation_tokens(
        self, context: str, continuations: Sequence[str]
    ) -> tuple[list[int], list[list[int] | None]]:
        """Token ids of ``context``, and for each continuation the ids ``context + c`` has
        after the context's, or None when the two texts' tokens part within the context.

        The context is encoded once; the continuations are encoded after the context's last
        line only, in one batch. That is exact when the last line encodes alone as it does
        within the context (checked; the tokenizer splits words at a line break); otherwise
        the whole texts are encoded.
        """
        self._require_loaded()
        context_ids = self.encode(context)
        tail, start = context, context_ids
        cut = context.rstrip().rfind("\n")
        if cut > 0:
            line = self.encode(context[cut:])
            if len(line) < len(context_ids) and context_ids[-len(line) :] == line:
                tail, start = context[cut:], line
        batch: list[list[int]] = self._tokenizer([tail + c for c in continuations])["input_ids"]
        return context_ids, [
            ids[len(start) :] if ids[: len(start)] == start else None for ids in batch
        ]

    def forward(self, ids: Sequence[int], **kwargs: Any) -> torch.Tensor:
        """Log-softmax over the vocabulary at each position of one forward pass over ``ids``.

        Extra keyword arguments go to the model (``cache``, ``attention_mask``,
        ``position_ids``, ``logits_to_keep``); the result has shape ``(positions, vocab)``.
        """
        self._require_loaded()
        inputs = torch.tensor([list(ids)], dtype=torch.long, device=self._device)
        moved = {
            key: value.to(self._device) if isinstance(value, torch.Tensor) else value
            for key, value in kwargs.items()
        }
        with torch.inference_mode():
            logits = self._model(input_ids=inputs, use_cache="cache" in kwargs, **moved).logits
            return torch.log_softmax(logits[0].float(), dim=-1)

    def new_cache(self) -> Any:
        """An empty key/value cache laid out for this model (sliding-window layers included)."""
        from transformers import DynamicCache

        self._require_loaded()
        return DynamicCache(config=self._model.config)

    def shared_opening(self, ids: Sequence[int], ends: Sequence[int]) -> tuple[list[int], Any]:
        """A cache to start a session on ``ids`` from: a copy of the last opening prompt's,
        cut to the whole paragraphs it shares with ``ids`` (``ends``: :meth:`paragraph_ends`
        of ``ids``), with those tokens; nothing shared gives an empty cache."""
        if self._opening is not None:
            known, cache = self._opening
            common = common_prefix_length(known, ids)
            shared = max((end for end in ends if end <= common), default=0)
            if shared > 0:
                start = copy.deepcopy(cache)
                if shared < len(known):
                    start.crop(shared - len(known))
                return known[:shared], start
        return [], self.new_cache()

    def remember_opening(self, ids: Sequence[int], cache: Any) -> None:
        """Keep a copy of the cache of a session's opening paragraphs (the part of its first
        prompt encoded apart from the option trie), for the sessions after it."""
        self._opening = (list(ids), copy.deepcopy(cache))

    def paragraph_ends(self, ids: Sequence[int]) -> list[int]:
        """Where an opening prompt's paragraphs end: the positions after each run of newline
        tokens that holds a blank line, before the last token (which is encoded with the
        option trie)."""
        ends: list[int] = []
        before = ""
        for position, token in enumerate(ids[:-1], start=1):
            text = self._token_text.get(token)
            if text is None:
                text = self._token_text[token] = self._tokenizer.decode([token])
            if text.endswith("\n") and (before + text).endswith("\n\n"):
                if ends and ends[-1] == position - 1:
                    ends.pop()
                ends.append(position)
            before = text
        return ends

    def token_logprobs(self, text: str) -> tuple[TokenLogprob, ...]:
        """Every token of ``text`` with its character offset and log-probability (one pass)."""
        ids = self.encode(text)
        if not ids:
            return ()
        logprobs = self.forward(ids)
        tokens: list[TokenLogprob] = []
        decoded = ""
        for index, token_id in enumerate(ids):
            upto = self._tokenizer.decode(ids[: index + 1])
            piece = upto[len(decoded) :]
            value = None if index == 0 else float(logprobs[index - 1, token_id])
            tokens.append(TokenLogprob(text=piece, offset=len(decoded), logprob=value))
            decoded = upto
        return tuple(tokens)

    def _greedy(self, prompt: str, max_tokens: int, stop: tuple[str, ...]) -> tuple[str, int]:
        """transformers' ``generate`` without sampling; its stop-string criterion needs the
        tokenizer. A fresh generation config, so the model's own (a sampling temperature,
        say) never applies."""
        from transformers import GenerationConfig

        ids = self.encode(prompt)
        configure: Any = GenerationConfig
        config = configure(
            do_sample=False,
            max_new_tokens=max_tokens,
            stop_strings=list(stop) or None,
            eos_token_id=self._tokenizer.eos_token_id,
            pad_token_id=self._tokenizer.pad_token_id or self._tokenizer.eos_token_id,
        )
        inputs = torch.tensor([ids], dtype=torch.long, device=self._device)
        with torch.inference_mode():
            output = self._model.generate(
                inputs,
                attention_mask=torch.ones_like(inputs),
                generation_config=config,
                tokenizer=self._tokenizer,
            )
        new = output[0, len(ids) :].tolist()
        text: str = self._tokenizer.decode(new, skip_special_tokens=True)
        return text, len(ids) + max(len(new) - 1, 0)

    def _require_loaded(self) -> None:
        if self._model is None:
            raise RuntimeError("TransformersBackend.load() must be called before scoring.")


def _load_pretrained(source: Path, extra: dict[str, str], device: torch.device) -> tuple[Any, Any]:
    from transformers import AutoModelForCausalLM, AutoTokenizer
    from transformers.utils import logging as transformers_logging

    quiet: Any = transformers_logging.disable_progress_bar
    quiet()
    dtype = torch.float32 if device.type == "cpu" else "auto"
    try:
        # The GGUF reader draws its own tqdm bar on stderr, which would garble a console.
        with contextlib.redirect_stderr(io.StringIO()):
            tokenizer = AutoTokenizer.from_pretrained(str(source), local_files_only=True, **extra)
            model: Any = AutoModelForCausalLM.from_pretrained(
                str(source), local_files_only=True, dtype=dtype, attn_implementation="sdpa", **extra
            )
    except (OSError, ValueError, KeyError) as error:
        raise UserError(
            f"Could not load a model from {source / extra.get('gguf_file', '')}: "
            f"{' '.join(str(error).split())}. {_MODEL_ADVICE[:-1]}; nothing is downloaded.",
            [Setting.MODEL],
        ) from error
    return model.to(device), tokenizer


def _save_entry(entry: Path, model: Any, tokenizer: Any) -> None:
    """Write the dequantised model to the cache; a cache that cannot be written is skipped.

    transformers refuses ``save_pretrained`` on a model loaded from GGUF, so the weights are
    written with safetensors (shared tensors once) and the config without its GGUF
    quantisation entry.
    """
    from safetensors.torch import save_model

    config = copy.deepcopy(model.config)
    if hasattr(config, "quantization_config"):
        del config.quantization_config
    try:
        staging = weights_cache.new_staging(entry)
    except OSError:
        return
    try:
        config.save_pretrained(str(staging))
        save_model(model, str(staging / "model.safetensors"))
        tokenizer.save_pretrained(str(staging))
        weights_cache.write_marker(staging)
        if entry.exists():
            shutil.rmtree(entry)
        staging.rename(entry)
    except (OSError, ValueError, UserError):  # UserError: an atomic write that failed
        shutil.rmtree(staging, ignore_errors=True)


class _NaiveSession(ScoringSession):
    """The reference: one full forward pass per continuation, nothing reused."""

    def __init__(self, backend: TransformersBackend, prompt: str) -> None:
        super().__init__(backend.model, prompt)
        self._backend = backend

    def continuation_logprobs(
        self, continuations: Sequence[str], *, suffix: str = ""
    ) -> tuple[tuple[float, ...], ...]:
        context = self._text + suffix
        context_ids = self._backend.encode(context)
        return tuple(self._one(context_ids, context + c) for c in continuations)

    def _one(self, context_ids: list[int], full: str) -> tuple[float, ...]:
        ids = self._backend.encode(full)
        start = common_prefix_length(context_ids, ids)
        if start == 0:
            raise UserError("The prompt is too short to score options after it; add context.")
        logprobs = self._backend.forward(ids)
        self._forwarded += len(ids)
        return tuple(float(logprobs[i - 1, ids[i]]) for i in range(start, len(ids)))


class _CachedSession(ScoringSession):
    """Keeps the key/value cache of the prompt; scores options in one packed trie pass.

    :meth:`extend` only appends text; the next scoring call encodes the new prompt tokens and
    the options' trie in the same forward pass, so a decision costs one pass.
    """

    def __init__(self, backend: TransformersBackend, prompt: str) -> None:
        super().__init__(backend.model, prompt)
        self._backend = backend
        self._cache: Any = backend.new_cache()
        self._ids: list[int] = []
        self._last = torch.empty(0)

    def continuation_logprobs(
        self, continuations: Sequence[str], *, suffix: str = ""
    ) -> tuple[tuple[float, ...], ...]:
        if not suffix:
            return self._score(self._text, continuations)
        self._sync(self._backend.encode(self._text), _Trie(()))
        saved_ids, saved_last = self._ids, self._last
        try:
            return self._score(self._text + suffix, continuations)
        finally:
            self._restore(saved_ids, saved_last)

    def _restore(self, ids: list[int], last: torch.Tensor) -> None:
        if common_prefix_length(self._ids, ids) == len(ids):
            self._truncate(len(ids))
            self._ids, self._last = ids, last
        else:
            self._sync(ids, _Trie(()))

    def _truncate(self, length: int) -> None:
        if length == 0:
            self._cache = self._backend.new_cache()
        elif length < len(self._ids):
            self._cache.crop(length - len(self._ids))
        self._ids = self._ids[:length]

    def _score(self, context: str, continuations: Sequence[str]) -> tuple[tuple[float, ...], ...]:
        context_ids, suffixes = self._backend.continuation_tokens(context, continuations)
        trie = _Trie([s for s in suffixes if s is not None])
        last, node_logprobs = self._sync(context_ids, trie)
        naive = _NaiveSession(self._backend, context)
        results: list[tuple[float, ...]] = []
        for continuation, tokens in zip(continuations, suffixes, strict=True):
            if tokens is None:
                results.append(naive.continuation_logprobs([continuation])[0])
                continue
            values = [float(last[tokens[0]])]
            values.extend(
                float(node_logprobs[trie.index(tokens[:k]), tokens[k]])
                for k in range(1, len(tokens))
            )
            results.append(tuple(values))
        self._forwarded += naive.tokens_forwarded
        return tuple(results)

    def _sync(self, ids: list[int], trie: _Trie) -> tuple[torch.Tensor, torch.Tensor]:
        """Make the cache hold ``ids`` and forward ``trie`` after them, in one pass.

        Returns the log-probabilities after the last of ``ids`` and at every trie node. Rows
        for new prompt tokens are causal; trie rows see the whole prompt and their ancestors.
        Only those rows go through the output layer (a 49k-word softmax for SmolLM2): the
        other new prompt tokens need their keys and values, not their next-token scores.
        """
        if not ids:
            raise UserError("The prompt is empty; scoring needs some context before the options.")
        if not self._ids:
            self._open(ids)
        if ids == self._ids:
            new: list[int] = []
        else:
            self._truncate(min(common_prefix_length(self._ids, ids), len(ids) - 1))
            new = ids[len(self._ids) :]
        keep, size = len(self._ids), len(trie.tokens)
        if not size:
            if new:
                self._last = self._backend.forward(new, cache=self._cache, logits_to_keep=1)[-1]
                self._forwarded += len(new)
                self._ids = ids
            return self._last, torch.empty(0)
        rows = len(new) + size
        mask = torch.zeros(rows, keep + rows, dtype=torch.bool)
        mask[:, :keep] = True
        mask[: len(new), keep : keep + len(new)] = torch.ones(len(new), len(new)).tril().bool()
        mask[len(new) :, keep : keep + len(new)] = True
        mask[len(new) :, keep + len(new) :] = trie.ancestry()
        positions = [*range(keep, len(ids)), *(len(ids) + d - 1 for d in trie.depths)]
        try:
            logprobs = self._backend.forward(
                [*new, *trie.tokens],
                cache=self._cache,
                attention_mask=mask[None, None],
                position_ids=torch.tensor([positions], dtype=torch.long),
                logits_to_keep=size + (1 if new else 0),
            )
        finally:
            self._cache.crop(-size)
            self._forwarded += rows
        if new:
            self._last = logprobs[0]
        self._ids = ids
        return self._last, logprobs[1:] if new else logprobs

    def _open(self, ids: list[int]) -> None:
        """Start the cache of an opening prompt: the paragraphs it shares with the last
        opening, then each further paragraph in a pass of its own, kept for the sessions
        after it; the rest is left to the pass with the option trie."""
        ends = self._backend.paragraph_ends(ids)
        self._ids, self._cache = self._backend.shared_opening(ids, ends)
        for end in ends:
            if end > len(self._ids):
                block = ids[len(self._ids) : end]
                self._backend.forward(block, cache=self._cache, logits_to_keep=1)
                self._forwarded += len(block)
                self._ids = ids[:end]
        if self._ids:
            self._backend.remember_opening(self._ids, self._cache)


class _Trie:
    """The proper, non-empty prefixes of token sequences, each once, parents before children.

    Node ``i`` is the sequence ending in ``tokens[i]``; its logits predict the next token of
    every option that continues that prefix.
    """

    def __init__(self, sequences: Sequence[Sequence[int]]) -> None:
        self.tokens: list[int] = []
        self.parents: list[int | None] = []
        self.depths: list[int] = []
        self._index: dict[tuple[int, ...], int] = {}
        for sequence in sequences:
            for depth in range(1, len(sequence)):
                key = tuple(sequence[:depth])
                if key in self._index:
                    continue
                self._index[key] = len(self.tokens)
                self.tokens.append(sequence[depth - 1])
                self.parents.append(self._index.get(key[:-1]))
                self.depths.append(depth)

    def ancestry(self) -> torch.Tensor:
        """Boolean matrix: entry ``[i, j]`` is whether node ``j`` is node ``i`` or its ancestor."""
        size = len(self.tokens)
        matrix = torch.zeros(size, size, dtype=torch.bool)
        for node, parent in enumerate(self.parents):
            if parent is not None:
                matrix[node] = matrix[parent]
            matrix[node, node] = True
        return matrix

    def index(self, prefix: Sequence[int]) -> int:
        """Node of a proper prefix of one of the sequences."""
        return self._index[tuple(prefix)]
