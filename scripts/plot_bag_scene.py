"""Render what `mooring_ros view` puts in the Rerun recording, as a static picture.

    .venv/bin/python scripts/plot_bag_scene.py BAG OUT.png

The 3D lines coloured by tension at the last node cloud, and the fairlead tension series.
(The README uses it because this machine cannot screenshot the Rerun viewer: its software
Vulkan renders a black window under Xvfb.)
"""
import sys

import matplotlib

matplotlib.use("Agg")
import matplotlib.pyplot as plt  # noqa: E402
import numpy as np  # noqa: E402

from mooring_ros.bag import read_messages  # noqa: E402
from mooring_ros.ros.conversions import cloud_to_array, stamp_to_sec  # noqa: E402
from mooring_ros.viz.rerun_view import colours  # noqa: E402


def main(bag: str, out: str) -> None:
    cloud, series, names = None, [], None
    for topic, _, _, msg in read_messages(bag, ["/mooring/nodes", "/mooring/tensions",
                                                "/mooring/wrench"]):
        if topic == "/mooring/nodes":
            cloud = cloud_to_array(msg)
            t_now = stamp_to_sec(msg.header.stamp)
        elif topic == "/mooring/wrench":
            t_w = stamp_to_sec(msg.header.stamp)
        else:
            names = msg.layout.dim[0].label.split(":", 1)[1].split(",")
            series.append((t_w, np.asarray(msg.data)[::2]))
    fig = plt.figure(figsize=(12, 5))
    ax = fig.add_subplot(1, 2, 1, projection="3d")
    scale = 2.0 * float(np.max(cloud["tension"]))
    for j in np.unique(cloud["line"]):
        p = cloud[cloud["line"] == j]
        ten = 0.5 * (p["tension"][1:] + p["tension"][:-1])
        c = colours(ten / scale) / 255.0
        for k in range(len(p) - 1):
            ax.plot(p["x"][k:k + 2], p["y"][k:k + 2], p["z"][k:k + 2], color=c[k], lw=2)
        ax.scatter(p["x"][0], p["y"][0], p["z"][0], color="saddlebrown", s=20)
        ax.scatter(p["x"][-1], p["y"][-1], p["z"][-1], color="gold", s=20)
    r = float(np.max(np.abs(cloud["x"])))
    xx, yy = np.meshgrid([-r, r], [-r, r])
    ax.plot_surface(xx, yy, np.full_like(xx, float(np.min(cloud["z"]))), alpha=0.2,
                    color="tan")
    ax.set_title(f"world: lines coloured by tension, t = {t_now:.2f} s")
    ax.set_xlabel("x (m)")
    ax.set_ylabel("y (m)")
    ax.set_zlabel("z (m)")
    ax2 = fig.add_subplot(1, 2, 2)
    t = np.array([s[0] for s in series])
    v = np.array([s[1] for s in series])
    for j, n in enumerate(names):
        ax2.plot(t, v[:, j] / 1e3, label=f"tension/{n}/fairlead")
    ax2.set_xlabel("bag_time (s)")
    ax2.set_ylabel("kN")
    ax2.legend()
    ax2.grid(alpha=0.3)
    fig.tight_layout()
    fig.savefig(out, dpi=80)


if __name__ == "__main__":
    main(sys.argv[1], sys.argv[2])
