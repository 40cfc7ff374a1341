"""esr-batch: remesh whole folders of meshes, one process per file, on this machine's cores or
on a Dask cluster.

    esr-batch IN OUT [esr-batch options] [esr-remesh options]
    python -m esr_batch IN OUT ...            (the same; build/bin/esr-batch runs this)

IN is a folder (searched recursively), a glob pattern, a list file (one path a line) or one
mesh; OUT is the output folder, where each result keeps the input's relative path and format.
Every option that is not esr-batch's own goes unchanged to each file's run: esr-remesh's for
the formats the core reads (OFF, OBJ, PLY, STL), `blender -b --python batch_remesh.py` for the
formats only Blender reads (blend, glTF, FBX). The modules:

    inputs      which files a batch has and where each result goes
    mesh_size   vertex and face counts from a file's header, for the memory estimate
    job         one file in its own process: time limit, peak memory, atomic output
    manifest    the JSON-lines record of every file, and what a rerun may skip
    local_pool  jobs on this machine, as many at once as cores and memory allow
    dask_pool   jobs on a Dask cluster (an existing scheduler, or a LocalCluster)
    progress    the progress bar (a terminal) or one line per file (a log)
    cli         the command line: arguments, checks, summary, exit status
"""
