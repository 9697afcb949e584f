"""Where studies are kept: Optuna's RDB storage on one SQLite file, marked as mazeplan's, opened read-only
to read, and the converter of the store format before.

A new storage backend goes here: a module beside ``storage`` (:class:`StudyStorage`: open a study by its
:class:`StudyInfo`, add a trial once, read the trials back as :class:`StoredTrial`), chosen where
:func:`~mazeplan.tune.study.create_study` opens its ``store``. ``migrate`` converts the format before.
Private: ``_file`` (the file's marker and version, and the checks that refuse anything else untouched).
The store reads the tuner's terms (space, outcome), never the study, its strategies or the engines.
"""

from mazeplan.tune.store._file import StoreError, describe_scenario, maze_digest
from mazeplan.tune.store.migrate import Migrated, migrate
from mazeplan.tune.store.storage import OUTCOME_ATTR, StoredTrial, StudyInfo, StudyStorage, storage_path

__all__ = ["OUTCOME_ATTR", "Migrated", "StoreError", "StoredTrial", "StudyInfo", "StudyStorage", "describe_scenario",
           "maze_digest", "migrate", "storage_path"]
