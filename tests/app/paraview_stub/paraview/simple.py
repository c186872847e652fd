"""paraview.simple stand-in: every function returns a proxy that takes any property; calls and
property assignments are appended, one JSON object a line, to the file named by PARAVIEW_STUB_LOG;
SaveScreenshot and SaveAnimation write an empty file where ParaView writes its images."""
import json
import os


def _log(entry):
    path = os.environ.get("PARAVIEW_STUB_LOG")
    if path:
        with open(path, "a") as f:
            f.write(json.dumps(entry, default=repr) + "\n")


class _ArrayInfo:
    def GetRange(self, component=0):
        return (0.001, 0.004)


class _Arrays:
    def __getitem__(self, name):
        _log({"array": name})
        return _ArrayInfo()


class Proxy:
    def __init__(self, kind, **params):
        object.__setattr__(self, "_kind", kind)
        object.__setattr__(self, "_props", dict(params))
        object.__setattr__(self, "PointData", _Arrays())
        object.__setattr__(self, "TimestepValues", [0.0, 0.5, 1.0])

    def __setattr__(self, name, value):
        self._props[name] = value
        _log({"set": self._kind, "property": name, "value": value})

    def __getattr__(self, name):
        if name.startswith("__"):
            raise AttributeError(name)
        if name in self._props:
            return self._props[name]

        def method(*args, **kwargs):
            _log({"method": self._kind + "." + name, "args": args, "kwargs": kwargs})
            return Proxy(name)
        return method


def SaveScreenshot(filename, *args, **params):
    _log({"call": "SaveScreenshot", "args": [filename] + list(args), "params": params})
    open(filename, "w").close()


def SaveAnimation(filename, *args, **params):
    _log({"call": "SaveAnimation", "args": [filename] + list(args), "params": params})
    stem, ext = os.path.splitext(filename)
    open(stem + ".0000" + ext, "w").close()


def __getattr__(name):
    def function(*args, **params):
        _log({"call": name, "args": args, "params": params})
        return Proxy(name, **params)
    return function
