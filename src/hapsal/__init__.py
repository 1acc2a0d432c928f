"""hapsal: haptic salience pipeline (Al-Saadi dissertation reproduction).

Stages live in sub-packages named after the pipeline: ``twin`` (digital twins),
``io`` (raw importers), ``torque`` (eq. 2.1), ``segmentation`` (2.1.5), ``features``
(2.3, Table 2.2), ``classification`` (2.4.2, 2.5), ``hri`` (Chapter 3 control),
``statistics`` (3.2.2.1), ``figures`` and ``report``.
"""

__version__ = "0.1.0"
