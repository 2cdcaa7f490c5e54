"""Plot a results CSV of ``mooring_ros simulate``: fairlead tensions and the mooring force."""
import sys

import matplotlib

matplotlib.use("Agg")
import matplotlib.pyplot as plt  # noqa: E402

from mooring_ros.io.results import read_csv  # noqa: E402


def main(src: str, dst: str) -> None:
    header, data = read_csv(src)
    t = data[:, 0]
    fig, (a, b) = plt.subplots(2, 1, figsize=(10, 6), sharex=True)
    for i, name in enumerate(header):
        if name.endswith(".fairlead_tension"):
            a.plot(t, data[:, i] / 1e3, label=name.split(".")[0])
        if name.startswith("force_"):
            b.plot(t, data[:, i] / 1e3, label=name)
    a.set_ylabel("fairlead tension (kN)")
    b.set_ylabel("mooring force on platform (kN)")
    b.set_xlabel("time (s)")
    a.legend()
    b.legend()
    a.grid(alpha=0.3)
    b.grid(alpha=0.3)
    fig.tight_layout()
    fig.savefig(dst, dpi=90)
    print(f"plot: {dst}", file=sys.stderr)


if __name__ == "__main__":
    main(sys.argv[1], sys.argv[2])
