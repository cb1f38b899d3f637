import numpy as np
import torch as th

from gcslnf_reproduction.instruments.cloning import goal_conditioned_policy, predicted_actions, train_classifier


def test_the_classifier_learns_a_separable_action_and_repeats_under_its_seed():
    x = np.random.default_rng(0).normal(size=(2000, 8)).astype(np.float32)
    y = x[:, :5].argmax(1)
    net = train_classifier(x, y, steps=300, seed=1)
    with th.no_grad():
        accuracy = float((net(th.as_tensor(x)).argmax(1).numpy() == y).mean())
    assert accuracy > 0.9
    again = train_classifier(x, y, steps=300, seed=1)
    assert all(th.equal(a, b) for a, b in zip(net.state_dict().values(), again.state_dict().values(), strict=True))


def test_the_greedy_policy_acts_as_the_classifier_on_observation_and_goal():
    x = np.random.default_rng(0).normal(size=(2000, 8)).astype(np.float32)
    y = x[:, :5].argmax(1)
    net = train_classifier(x, y, steps=300, seed=1)
    policy = goal_conditioned_policy(net)
    actions = [policy(None, {"observation": row[:4], "desired_goal": row[4:]}) for row in x[:50]]
    assert actions == list(predicted_actions(net, x[:50]))


def test_predicted_actions_are_the_argmax_of_a_hand_made_net():
    x = np.random.default_rng(0).normal(size=(200, 8)).astype(np.float32)
    net = th.nn.Linear(8, 5, bias=False)  # logits are the first five inputs
    with th.no_grad():
        net.weight.copy_(th.cat([th.eye(5), th.zeros(5, 3)], dim=1))
    assert np.array_equal(predicted_actions(net, x), x[:, :5].argmax(1))
