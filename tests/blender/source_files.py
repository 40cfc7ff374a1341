"""Files of the repository loaded as modules on their own, without registering the add-on
package (conversion.py and native_loader.py need no package; build_addon.py and the batch
script are scripts)."""
import importlib.util
import pathlib

ROOT = pathlib.Path(__file__).resolve().parents[2]


def load(name, path):
    """The module made by running the file at `path` (relative to the repository) as `name`."""
    spec = importlib.util.spec_from_file_location(name, ROOT / path)
    module = importlib.util.module_from_spec(spec)
    spec.loader.exec_module(module)
    return module
