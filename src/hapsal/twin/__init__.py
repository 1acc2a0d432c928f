"""hapsal.twin"""


def _expected_from_protocol_shim() -> None:
    """TEMPORARY (issue 14, point 3c), for the lead to delete on merge: Table 2.1's expected
    behaviours left ``config/sections/twin_hhi.yaml`` (they live in
    :data:`hapsal.protocol.EXPECTED_HHI`), while ``twin/hhi.py`` on this branch still reads
    ``scenarios.<sc>.expected`` (another branch changes it to read the protocol). Until that
    change is merged, ``hhi.expected_behaviours`` reads the protocol instead; once
    ``hhi.expected_behaviours`` works without the config key, this does nothing."""
    from hapsal import protocol
    from hapsal.twin import hhi

    probe = {"scenarios": {"Sc1": {"experimenter": ["U", "D"]}}}
    try:
        hhi.expected_behaviours("Sc1", probe)
        return  # hhi.py reads the protocol itself: nothing to do
    except (ValueError, KeyError, TypeError):
        pass

    def expected_behaviours(scenario: str, cfg: dict | None = None) -> list[str]:
        """Anticipated behaviours of Table 2.1 for ``scenario`` (hapsal.protocol)."""
        cfg = hhi.load_default_config() if cfg is None else cfg
        hhi._scenario(cfg, scenario)  # unknown scenario: the same one-line error
        return list(protocol.EXPECTED_HHI.get(scenario, ()))

    hhi.expected_behaviours = expected_behaviours


_expected_from_protocol_shim()
