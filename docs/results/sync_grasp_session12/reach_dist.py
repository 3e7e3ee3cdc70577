"""python docs/results/sync_grasp_session12/reach_dist.py <processed> [overrides]: each pair's palm-to-reach-target distance and object height every 10 control steps (squeeze 0.1 from the lift on)."""
import sys

sys.path.insert(0, str(__import__("pathlib").Path(__file__).resolve().parents[1] / "sync_grasp_session11"))
from lift_trace import action, make

env, flex = make(sys.argv[1], sys.argv[2:])
td = env.reset()
for step in range(1, 300):
    td["action"] = action(env, flex, 0.1)
    nxt = env.step(td)["next"]
    if step % 10 == 0 or bool(nxt["done"][0]):
        pq = env.subgoals.quantities(env.reader.read(), env.seg)
        print(f"t={step*env.dt:.2f} seg={int(env.seg[0])} d_h2o_mm={(pq.d_h2o[0]*1e3).round().tolist()} h={(pq.height[0]*1e3).round().tolist()}")
    if bool(nxt["done"][0]):
        break
    td = nxt.clone()
