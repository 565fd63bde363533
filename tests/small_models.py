"""Small models shared by the API and result-contract tests."""

TWO_BODIES = {
    "bodies": {"plate": {"mass": 2.0, "centroid": [0, 0, 0.02], "inertia": [4e-3, 5e-3, 6e-3],
                         "points": {"acc": [0.03, 0.01, 0.04]}},
               "gyro": {"mass": 0.4, "centroid": [0.02, 0.0, 0.05],
                        "inertia": [2e-4, 3e-4, 2.5e-4]}},
    "joints": {
        "iso": {"connects": ["base", "plate"],
                "mounts": [{"at": [x, y, 0], "stiffness": [6e4, 6e4, 9e4],
                            "damping": [25, 25, 35], "travel": "4 mm"}
                           for x, y in ((.06, .05), (-.06, .05), (.06, -.05), (-.06, -.05))]},
        "hinge": {"connects": ["plate", "gyro"], "at": [0.02, 0, 0.04],
                  "stiffness": [4e6, 4e6, 4e6, 900, 900, 900],
                  "damping": [80, 80, 80, 0.02, 0.02, 0.02]}}}


def example_without_snubbers():
    """The bundled example with its snubbers removed: the linear model the exact linear
    references (state space, closed forms, pyyeti) describe."""
    import tomllib

    import mstmm
    data = tomllib.loads(mstmm.example_path().read_text())
    for joint in data["joints"].values():
        for mount in joint.get("mounts", [joint]):
            mount.pop("snubber", None)
    return mstmm.Model.from_dict(data)
