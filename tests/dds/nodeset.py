"""The node processes of a test: fcs_harness.nodes.NodeProcesses (a whole set through
fcs_launch, or one process by itself), and the helpers the tests import from here."""
import sys
from pathlib import Path

sys.path.insert(0, str(Path(__file__).resolve().parents[2] / "launch_scripts"))
from fcs_harness.nodes import NODES, NodeProcesses, exe_name  # noqa: E402
from fcs_harness.shm import SHM_PREFIXES, remove_leaked_shm, shm_files, shm_holders  # noqa: E402

NodeSet = NodeProcesses

__all__ = ["NodeSet", "NODES", "SHM_PREFIXES", "exe_name", "remove_leaked_shm", "shm_files", "shm_holders"]
