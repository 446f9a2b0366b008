"""The instructor's toolkit: the printable corrected key, grading answer sheets, the URDF.

* :mod:`app.instructor.key_page` — the corrected key as one HTML page (``GET /key``);
* :mod:`app.instructor.grading` — answer sheets read, checked and marked (``POST /api/grade``);
* :mod:`app.instructor.cli` — ``scara-lab key``, ``scara-lab grade``, ``scara-lab urdf``.

The URDF itself is a model export, in :mod:`models.urdf`.
"""
