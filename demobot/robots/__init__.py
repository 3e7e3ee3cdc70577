"""Robot models: example-robot-data URDFs composed into arm+hand chains, MuJoCo scenes, pinocchio models."""
