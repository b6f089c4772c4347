"""``ray start`` for the multi-node test, with every address kept on loopback.

Ray rewrites 127.0.0.1 to the machine's outward address, except when
RAY_ENABLE_WINDOWS_OR_OSX_CLUSTER=0, and then its ``ray start --address`` refuses to add a
node. The test keeps the whole cluster on 127.0.0.1 (two nodes on one machine need nothing
else), so this runs Ray's own ``ray start`` with that rewrite off; the node's processes
inherit the variable and keep to loopback as well.

python tests/ray_node.py start --address=127.0.0.1:PORT --node-ip-address=127.0.0.1 ...
"""

import os
import sys

os.environ["RAY_ENABLE_WINDOWS_OR_OSX_CLUSTER"] = "0"

from ray._private import ray_constants, services  # noqa: E402
from ray.scripts.scripts import main  # noqa: E402

ray_constants.ENABLE_RAY_CLUSTER = True  # let this node join (the check is for Windows/macOS)
services.resolve_ip_for_localhost = lambda host: host  # keep 127.0.0.1 as given

if __name__ == "__main__":
    sys.exit(main())
