"""Reading a tune: a study file with a ``tune:`` block, or a ``kind: tune`` file naming its study."""

from __future__ import annotations

from dataclasses import dataclass
from pathlib import Path
from typing import Union

from awdcli.config.files import read_mapping
from awdcli.config.library import resolve_ref
from awdcli.config.schemas.study import StudyConfig
from awdcli.config.schemas.tune import TuneConfig, TuneFileConfig
from awdcli.config.validation import validate
from awdcli.errors import InputError


@dataclass
class TuneSource:
    """A tune as read: its base study, the tune block and the file the block came from."""

    name: str
    description: str
    study: StudyConfig
    tune: TuneConfig
    file: Path  # the file holding the tune block (errors name it)


def load_tune(path: Union[str, Path]) -> TuneSource:
    """Load a tune from a study file with a ``tune:`` block or from a ``kind: tune`` file.

    Raises
    ------
    InputError
        For a bad file, a study without a tune block, or a bad base study.
    """
    from awdcli.config.loader import load_study

    p = Path(path)
    data = read_mapping(p)
    kind = data.get("kind", "study")
    if kind == "study":
        study = load_study(p)
        if study.tune is None:
            raise InputError("the study has no tune: block (variables, objectives, budget)", file=p, field="tune")
        return TuneSource(study.name, study.description, study, study.tune, p)
    if kind != "tune":
        raise InputError(f"expected kind 'study' (with a tune: block) or 'tune', found {kind!r}",
                         file=p, field="kind")
    cfg = validate(TuneFileConfig, data, file=p)
    study_path = resolve_ref(cfg.study, "study", p.parent, file=p, field="study")
    study = load_study(study_path)
    return TuneSource(cfg.name or study.name, cfg.description or study.description, study, cfg.tune, p)
