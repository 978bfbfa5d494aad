"""pegnav.Env and pegnav.VectorEnv: whole episodes, one step per decision."""
import math

import numpy as np
import pytest

import pegnav

OBS_KEYS = {"node_features", "edge_index", "robot_index", "frontier_indices", "frontier_mask"}


def check_obs(obs):
    assert OBS_KEYS <= set(obs)
    n = obs["node_features"].shape[0]
    assert obs["node_features"].dtype == np.float32 and obs["node_features"].shape[1] >= 3
    assert obs["edge_index"].dtype == np.int64 and obs["edge_index"].shape[0] == 2
    assert obs["edge_index"].size == 0 or (0 <= obs["edge_index"].min() and obs["edge_index"].max() < n)
    assert obs["robot_index"].dtype == np.int64 and 0 <= int(obs["robot_index"]) < n
    f = obs["frontier_indices"]
    assert f.dtype == np.int64 and len(f) >= 1 and f.min() >= 0 and f.max() < n
    mask = obs["frontier_mask"]
    assert mask.dtype == np.bool_ and mask.shape == (n,)
    assert sorted(np.flatnonzero(mask).tolist()) == sorted(set(f.tolist()))
    assert obs["node_positions"].shape == (n, 2)


def run(env, choose, seed):
    obs, info = env.reset(seed=seed)
    check_obs(obs)
    assert info["travelled"] == 0.0
    total, steps = 0.0, 0
    while True:
        obs, reward, terminated, truncated, info = env.step(choose(obs))
        total += reward
        steps += 1
        if terminated or truncated:
            return total, steps, info
        check_obs(obs)
        assert reward <= 0.0  # R_p only, until the goal


def nearest(obs):
    """The frontier with the least distance robot -> frontier -> goal (nearest_to_goal)."""
    pos = obs["node_positions"]
    robot = obs["robot_pose"][:2]
    goal = obs["goal"]
    cost = [math.dist(pos[i], robot) + math.dist(goal, pos[i]) for i in obs["frontier_indices"]]
    return int(np.argmin(cost))


def test_random_actions_reach_the_goal(nearest_config):
    env = pegnav.Env(nearest_config, difficulty="easy", seed=0)
    rng = np.random.default_rng(7)
    reached = 0
    for seed in (1, 2, 3):
        total, steps, info = run(env, lambda o: int(rng.integers(len(o["frontier_indices"]))), seed)
        assert info["status"] in ("reached", "timeout", "stuck")
        assert info["seed"] == seed and info["map"] == f"generated:easy:{seed}"
        if info["success"]:
            reached += 1
            # The paper's reward as the trainer computes it: w * metres + r_arrival (the
            # config's training: block says r_arrival 20, w_path -0.1).
            assert total == pytest.approx(20.0 - 0.1 * info["path_length"], abs=1e-6)
            assert 0 < info["spl"] <= 1
            assert info["spl"] == pytest.approx(info["shortest_length"] / info["path_length"])
    assert reached >= 2


def test_nearest_frontier_actions_reach_the_goal_as_the_plugin_does(nearest_config):
    env = pegnav.Env(nearest_config, difficulty="easy")
    assert env.policy == "nearest_to_goal"
    assert env.reward_params == {"r_arrival": 20.0, "w_path": -0.1}
    for seed in (1, 4):
        obs, info = env.reset(seed=seed)
        agree = decisions = 0
        while True:
            mine = nearest(obs)
            agree += mine == env.policy_action()
            decisions += 1
            obs, reward, terminated, truncated, info = env.step(mine)
            if terminated or truncated:
                break
        assert terminated and info["success"] and info["reason"]
        assert agree >= 0.9 * decisions
        assert info["decisions"] >= decisions


def test_the_configured_policy_acting_through_env_is_the_plugin_run_by_eval(nearest_config):
    # policy_action() at every step is nearest_to_goal itself: the same episode as the
    # simulator runs it alone, decision for decision (same path length to the bit).
    env = pegnav.Env(nearest_config, difficulty="easy")
    for seed in (5, 6):
        env.reset(seed=seed)
        steps = 0
        while True:
            _, _, terminated, truncated, info = env.step(env.policy_action())
            steps += 1
            if terminated or truncated:
                break
        alone = env.run_policy(seed=seed)  # the same episode, the C++ loop alone
        assert info["success"] and alone["success"]
        assert alone["map"] == info["map"] and alone["seed"] == seed
        assert alone["path_length"] == info["path_length"]
        assert (alone["steps"], alone["decisions"]) == (info["steps"], info["decisions"])
        assert alone["decision"] == steps  # the policy was asked once per Env step


def test_reset_mid_episode_and_seed_sequence(nearest_config):
    env = pegnav.Env(nearest_config, difficulty="easy", seed=10)
    _, info = env.reset()
    assert info["seed"] >= 10
    first = info["seed"]
    env.step(0)
    _, info = env.reset()  # abandons the running episode
    assert info["seed"] > first
    _, info = env.reset(seed=3)
    assert info["seed"] >= 3
    env.close()
    with pytest.raises(ValueError, match="reset"):
        env.step(0)


def test_kinematic_episode(kinematic_config):
    env = pegnav.Env(kinematic_config, difficulty="easy")
    total, steps, info = run(env, lambda o: env.policy_action(), 2)
    assert info["success"], info["reason"]
    assert total == pytest.approx(10.0 - 0.05 * info["path_length"], abs=1e-6)  # the defaults


def test_vector_env_steps_all_and_resets_finished_ones(nearest_config):
    venv = pegnav.VectorEnv(2, nearest_config, difficulty="easy", seed=0)
    assert len(venv) == 2
    obs, infos = venv.reset(seed=20)
    assert [i["seed"] for i in infos][0] >= 20
    for o in obs:
        check_obs(o)
    ended = 0
    for _ in range(400):
        actions = venv.policy_actions()
        obs, rewards, terminated, truncated, infos = venv.step(actions)
        assert rewards.shape == (2,) and terminated.dtype == np.bool_
        for k in range(2):
            check_obs(obs[k])
            if terminated[k] or truncated[k]:
                ended += 1
                assert "final_info" in infos[k] and "spl" in infos[k]["final_info"]
                assert infos[k]["decision"] == 1  # already the next episode
        if ended >= 3:
            break
    assert ended >= 3
    venv.close()


def test_env_on_map_files(nearest_config, tmp_path):
    # A folder of dungeon PNGs (written here from generated maps), taken in natural order.
    for seed in (1, 2, 10):
        pegnav.sim.generate("easy", seed).save(str(tmp_path / f"map_{seed}.png"))
    env = pegnav.Env(nearest_config, maps=str(tmp_path))
    names = []
    for seed in range(3):
        obs, info = env.reset(seed=seed)
        names.append(info["map"].rsplit("/", 1)[-1])
        while True:
            obs, _, terminated, truncated, info = env.step(env.policy_action())
            if terminated or truncated:
                break
        assert info["success"], info["reason"]
    assert names == ["map_1.png", "map_2.png", "map_10.png"]
