"""Studies in Optuna's RDB storage on one SQLite file, which ``optuna.load_study``, ``optuna-dashboard``
and ``optuna.visualization`` open as they are.

Each mazeplan study is one Optuna study (minimise :meth:`~mazeplan.tune.outcome.Outcome.loss`):
its knobs are the trials' parameters (a knob with levels a ``CategoricalDistribution`` of them, a
range a ``FloatDistribution``), the whole outcome and its headline numbers the trials' user
attributes, and what identifies the study (maze, its digest, scenario, space, strategy, seed,
batch, planner, model) the study's user attributes.

Why Optuna's RDB storage on SQLite, not its journal storage: one finished trial is one SQLite
transaction (``create_new_trial`` with the finished trial as template), so a ``kill -9`` loses at
most the trials in flight, in WAL mode readers never block the writer, and the file is opened
read-only (immutable while no writer has it) so that reading never writes, not even a lock file;
a journal file's appends need a lock file beside it that a killed writer may leave behind.
Writers of one file take a lock on its folder (``flock``, released by the kernel when a process
dies) around opening a study and adding a trial, which is added only when the study does not hold
a trial of its number: two processes running the same study add each trial once.
"""

from __future__ import annotations

import contextlib
import fcntl
import json
import os
from collections.abc import Iterator
from dataclasses import asdict, dataclass
from pathlib import Path
from typing import Any

from mazeplan.errors import MazeplanError
from mazeplan.tune.outcome import Outcome
from mazeplan.tune.space import DesignSpace, Knob
from mazeplan.tune.store._file import StoreError, check_store, read_only_uri, unwritable

#: The trial's user attribute holding its whole outcome (as :mod:`mazeplan.tune.ordinal.optuna_sampler` reads it).
OUTCOME_ATTR = "mazeplan_outcome"
#: The trial's user attribute holding mazeplan's trial number (the order it was asked in; Optuna numbers
#: trials in the order they were told).
NUMBER_ATTR = "mazeplan_number"
#: The study's user attribute holding the key mazeplan finds it by.
KEY_ATTR = "mazeplan_key"


@dataclass(frozen=True)
class StoredTrial:
    """One finished trial as stored."""

    number: int
    design: dict[str, float]
    outcome: Outcome
    cache_hit: bool
    seconds: float


@dataclass(frozen=True)
class StudyInfo:
    """What identifies a study; ``batch`` None, ``planner`` and ``model`` empty: not known (a study
    converted from the store format before, which did not keep them)."""

    key: str
    maze: str
    maze_hash: str
    strategy: str
    seed: int
    space: dict[str, Any]
    scenario: dict[str, Any]
    batch: int | None = None
    planner: str = ""
    model: str = ""

    @property
    def name(self) -> str:
        """The Optuna study name: readable, unique by the key."""
        return f"{self.maze} {self.strategy} seed {self.seed} {self.key[:10]}"


def storage_path(url: str) -> str:
    """The file of a ``sqlite:///FILE`` storage URL (a plain path is itself).

    Example:
        >>> storage_path("sqlite:///runs/study.db"), storage_path("study.db")
        ('runs/study.db', 'study.db')
    """
    if url.startswith("sqlite:///"):
        return url[len("sqlite:///"):]
    if "://" in url:
        raise StoreError(f"--storage {url}: only SQLite storages are supported (sqlite:///FILE)")
    return url


def distribution(knob: Knob) -> Any:
    """The Optuna distribution of a knob: its levels as categories, or its range (log-scaled where
    the knob is and both ends are positive; Optuna samples no negative log range)."""
    from optuna.distributions import CategoricalDistribution, FloatDistribution

    if knob.discrete:
        return CategoricalDistribution(list(knob.levels))
    low, high = float(knob.low), float(knob.high)  # type: ignore[arg-type]
    return FloatDistribution(low, high, log=knob.log and low > 0)


def _quiet() -> contextlib.AbstractContextManager[None]:
    """Optuna's logger at warnings only, for a call that logs at info (creating a study)."""
    import optuna

    @contextlib.contextmanager
    def quiet() -> Iterator[None]:
        level = optuna.logging.get_verbosity()
        optuna.logging.set_verbosity(optuna.logging.WARNING)
        try:
            yield
        finally:
            optuna.logging.set_verbosity(level)

    return quiet()


class StudyStorage:
    """The study storage at ``path`` (``--store FILE`` or ``--storage sqlite:///FILE``), checked.

    Example:
        >>> import tempfile, os
        >>> from mazeplan.tune.space import DesignSpace, Knob
        >>> space = DesignSpace([Knob("gamma", (0.9, 0.99))])
        >>> info = StudyInfo("k", "maze", "0123", "random", 0, space.to_dict(), {}, 8, "fast")
        >>> o = Outcome(1.0, -7.0, 7.0, {}, 7, True, 2, 5, 0.01)
        >>> with tempfile.TemporaryDirectory() as d:
        ...     with StudyStorage(os.path.join(d, "s.db")) as s:
        ...         sid = s.open_study(info, space)
        ...         s.add_trial(sid, 0, {"gamma": 0.99}, o, False, 0.01)
        ...     with StudyStorage(os.path.join(d, "s.db"), read_only=True) as s:
        ...         [(i.strategy, [t.design for t in s.trials(sid)]) for sid, i in s.studies()]
        [('random', [{'gamma': 0.99}])]
    """

    def __init__(self, path: str, read_only: bool = False, hint: str = ""):
        self.path, self.read_only = storage_path(path), read_only
        self._spaces: dict[int, dict[str, Any]] = {}
        self._seen: dict[int, dict[int, StoredTrial]] = {}  # per study: mazeplan's trial number -> trial
        self._counted: dict[int, int] = {}  # per study: Optuna trials read into _seen
        self._folder = -1
        if not read_only:
            folder = Path(self.path).resolve().parent
            try:
                self._folder = os.open(folder, os.O_RDONLY | os.O_CLOEXEC | os.O_DIRECTORY)
            except OSError as err:
                why = "does not exist" if isinstance(err, FileNotFoundError) else f"cannot be opened ({err.strerror})"
                raise StoreError(f"{self.path}: the folder {folder} {why}") from None
        try:
            with self._locked():
                check_store(self.path, read_only=read_only, hint=hint)
                self._storage = self._open()
        except BaseException:
            self._release()
            raise

    def _open(self) -> Any:
        from optuna.storages import RDBStorage

        p = Path(self.path)
        url = f"sqlite:///{read_only_uri(p)}&uri=true" if self.read_only else f"sqlite:///{p}"
        try:
            with _quiet():
                storage = RDBStorage(url, engine_kwargs={"connect_args": {"timeout": 30.0}},
                                     skip_table_creation=self.read_only)
            if not self.read_only:  # WAL's own safe setting: a commit survives a kill, fsync at checkpoints only
                import sqlalchemy

                sqlalchemy.event.listen(storage.engine, "connect",
                                        lambda db, _: db.execute("PRAGMA synchronous=NORMAL"))
                storage.engine.dispose()  # connections made from now on have it
            return storage
        except RuntimeError as err:  # Optuna's schema check: the tables are of another Optuna version
            raise StoreError(f"{self.path}: {err}") from None
        except Exception as err:
            raise self._error(err) from None

    def _error(self, err: Exception) -> StoreError:
        text = str(getattr(err, "orig", None) or err)
        if not self.read_only and any(k in text for k in ("readonly", "read-only", "unable to open", "disk")):
            return unwritable(self.path, text)
        return StoreError(f"{self.path}: a damaged study store ({text.splitlines()[0] if text else err})")

    @property
    def optuna_storage(self) -> Any:
        """The Optuna storage (``optuna.load_study(study_name=info.name, storage=...)`` opens a study)."""
        return self._storage

    def load(self, info: StudyInfo) -> Any:
        """The ``optuna.Study`` of ``info``."""
        import optuna

        with self._guarded():
            return optuna.load_study(study_name=info.name, storage=self._storage)

    def __enter__(self) -> StudyStorage:
        return self

    def __exit__(self, *exc: object) -> None:
        self.close()

    def close(self) -> None:
        """Close the file."""
        storage = getattr(self, "_storage", None)
        if storage is not None:
            storage.engine.dispose()
            self._storage = None
        self._release()

    def _release(self) -> None:
        if self._folder >= 0:
            os.close(self._folder)
            self._folder = -1

    @contextlib.contextmanager
    def _locked(self) -> Iterator[None]:
        """The writers' lock (nothing for a reader)."""
        if self._folder < 0:
            yield
            return
        fcntl.flock(self._folder, fcntl.LOCK_EX)
        try:
            yield
        finally:
            fcntl.flock(self._folder, fcntl.LOCK_UN)

    @contextlib.contextmanager
    def _guarded(self) -> Iterator[None]:
        """Errors of the database as one clear line."""
        if getattr(self, "_storage", None) is None:
            raise MazeplanError(f"{self.path}: the study store is closed")
        try:
            yield
        except (MazeplanError, KeyboardInterrupt):
            raise
        except Exception as err:  # SQLAlchemy's and Optuna's errors, bad JSON in an attribute
            raise self._error(err) from None

    def open_study(self, info: StudyInfo, space: DesignSpace) -> int:
        """The id of the study ``info`` names, created if new; its attributes set (a converted study's
        missing ones filled in)."""
        import optuna

        if self.read_only:
            raise MazeplanError("a study storage opened to read cannot create studies")
        with self._locked(), self._guarded():
            try:
                study_id = self._storage.get_study_id_from_name(info.name)
            except KeyError:
                with _quiet():
                    study_id = self._storage.create_new_study([optuna.study.StudyDirection.MINIMIZE], info.name)
            have = self._storage.get_study_user_attrs(study_id)
            for key in ("maze_hash", "space", "strategy", "seed"):  # the key says they match: unless edited
                if have.get(key) not in (None, "") and info.maze_hash and have[key] != getattr(info, key):
                    raise StoreError(f"{self.path}: the study {info.name!r} holds another {key.replace('_', ' ')} "
                                     f"({have[key]!r}); it was left untouched")
            for key, value in self._attrs(info).items():
                if have.get(key) != value and (value not in (None, "") or key not in have):
                    self._storage.set_study_user_attr(study_id, key, value)
        self._spaces[study_id] = {k.name: distribution(k) for k in space.knobs}
        return int(study_id)

    @staticmethod
    def _attrs(info: StudyInfo) -> dict[str, Any]:
        d = asdict(info)
        d[KEY_ATTR] = d.pop("key")
        return d

    def studies(self) -> list[tuple[int, StudyInfo]]:
        """(id, info) of every mazeplan study, oldest first (an Optuna study without mazeplan's
        attributes, a creation cut short by a kill, is left out)."""
        with self._guarded():
            out = []
            for study in sorted(self._storage.get_all_studies(), key=lambda s: s._study_id):
                attrs = dict(study.user_attrs)
                if KEY_ATTR not in attrs:
                    continue
                attrs["key"] = attrs.pop(KEY_ATTR)
                names = StudyInfo.__dataclass_fields__
                out.append((study._study_id, StudyInfo(**{k: v for k, v in attrs.items() if k in names})))
            return out

    def trials(self, study_id: int) -> list[StoredTrial]:
        """The study's finished trials by number."""
        from optuna.trial import TrialState

        with self._guarded():
            frozen = self._storage.get_all_trials(study_id, deepcopy=False, states=(TrialState.COMPLETE,))
            return sorted((self._stored(t) for t in frozen), key=lambda t: t.number)

    @staticmethod
    def _stored(t: Any) -> StoredTrial:
        attrs = t.user_attrs
        return StoredTrial(int(attrs.get(NUMBER_ATTR, t.number)), {k: float(v) for k, v in t.params.items()},
                           Outcome.from_dict(attrs[OUTCOME_ATTR]), bool(attrs.get("cache_hit", False)),
                           float(attrs.get("seconds", 0.0)))

    def add_trial(self, study_id: int, number: int, design: dict[str, float], outcome: Outcome, cache_hit: bool,
                  seconds: float) -> StoredTrial | None:
        """Store finished trial ``number`` in one transaction, unless the study holds it already (another
        process running the same study added it): then that stored trial."""
        import optuna

        with self._locked(), self._guarded():
            held = self._sync(study_id).get(number)
            if held is not None:
                return held
            attrs = {NUMBER_ATTR: number, OUTCOME_ATTR: outcome.to_dict(),
                     "success_probability": outcome.success_probability,
                     "expected_true_cost": outcome.expected_true_cost, "path_steps": outcome.path_steps,
                     "cache_hit": bool(cache_hit), "seconds": float(seconds)}
            frozen = optuna.trial.create_trial(params=dict(design), distributions=self._spaces[study_id],
                                               value=outcome.loss(), user_attrs=json.loads(json.dumps(attrs)))
            self._storage.create_new_trial(study_id, template_trial=frozen)
        return None

    def _sync(self, study_id: int) -> dict[int, StoredTrial]:
        """The study's stored trials by mazeplan's number, read incrementally (Optuna numbers its trials
        0, 1, ... in the order they were added: only those added since the last call are read)."""
        seen = self._seen.setdefault(study_id, {})
        n = self._counted.get(study_id, 0)
        while True:
            try:
                tid = self._storage.get_trial_id_from_study_id_trial_number(study_id, n)
            except KeyError:
                break
            t = self._stored(self._storage.get_trial(tid))
            seen.setdefault(t.number, t)
            n += 1
        self._counted[study_id] = n
        return seen


__all__ = ["KEY_ATTR", "NUMBER_ATTR", "OUTCOME_ATTR", "StoredTrial", "StudyInfo", "StudyStorage", "distribution",
           "storage_path"]
