# The Python half of python_bench: a warm shadediff.render of the frames
# python_bench renders through pipeline::renderFrame, timed in this process.
# Usage: python3 bench/python_render.py ROUNDS; prints one JSON object:
# {"raster": median seconds, "raytrace": median seconds}.
import json
import statistics
import sys
import time

import shadediff as sd

rounds = int(sys.argv[1])
scene = sd.scene("teapot")
out = {}
for renderer in ("raster", "raytrace"):
    for _ in range(3):  # warm: the GL context, the program cache, Embree's device
        sd.render(scene, renderer=renderer, shading="phong")
    times = []
    for _ in range(rounds):
        start = time.perf_counter()
        sd.render(scene, renderer=renderer, shading="phong")
        times.append(time.perf_counter() - start)
    out[renderer] = statistics.median(times)
print(json.dumps(out))
