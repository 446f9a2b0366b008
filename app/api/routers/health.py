"""``GET /api/health``."""

from __future__ import annotations

from importlib.metadata import PackageNotFoundError, version

from fastapi import APIRouter

from app.api.schemas import Health

router = APIRouter(prefix="/api", tags=["health"])


def _version() -> str:
    try:
        return version("scara-lab")
    except PackageNotFoundError:
        return "unknown"


@router.get("/health", response_model=Health)
def health() -> Health:
    return Health(status="ok", version=_version())
