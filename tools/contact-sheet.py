#!/usr/bin/env python3
"""Contact sheet of annotated frames (docs/training-data.md): the first N frames of a folder rendered with
--annotations, each with its COCO skeleton drawn (green: both ends visible, orange: an end occluded), its
keypoints (white visible, red occluded) and its COCO bbox (cyan), tiled by oiiotool --mosaic.

  tools/contact-sheet.py FOLDER OUT.png [--count 16] [--columns 4] [--tile 128]
"""
import argparse
import json
import os
import subprocess
import sys


def main():
    ap = argparse.ArgumentParser()
    ap.add_argument("folder")
    ap.add_argument("out")
    ap.add_argument("--count", type=int, default=16)
    ap.add_argument("--columns", type=int, default=4)
    ap.add_argument("--tile", type=int, default=128)
    a = ap.parse_args()
    coco = json.load(open(os.path.join(a.folder, "annotations.coco.json")))
    images = {im["id"]: im for im in coco["images"]}
    skeleton = coco["categories"][0]["skeleton"]
    anns = coco["annotations"][: a.count]
    if not anns:
        sys.exit(f"{a.folder}: no annotations")
    cmd = ["oiiotool"]
    for ann in anns:
        im = images[ann["image_id"]]
        cmd += [os.path.join(a.folder, im["file_name"]), "--ch", "R,G,B"]
        kp = ann["keypoints"]
        pt = lambda i: (kp[3 * i], kp[3 * i + 1], kp[3 * i + 2])
        # COCO coordinates are continuous (pixel centre at +0.5); oiiotool draws at integer pixel indices.
        ix = lambda v: str(int(v))
        x, y, w, h = ann["bbox"]
        cmd += ["--box:color=0,0.9,0.9", f"{ix(x)},{ix(y)},{ix(x + w)},{ix(y + h)}"]
        for p, q in skeleton:
            (x0, y0, v0), (x1, y1, v1) = pt(p - 1), pt(q - 1)
            if v0 and v1:
                colour = "0.2,1,0.2" if v0 == 2 and v1 == 2 else "1,0.55,0"
                cmd += [f"--line:color={colour}", f"{ix(x0)},{ix(y0)},{ix(x1)},{ix(y1)}"]
        for i in range(21):
            u, v, vis = pt(i)
            if vis:
                colour = "1,1,1" if vis == 2 else "1,0.1,0.1"
                cmd += [f"--box:color={colour}:fill=1", f"{ix(u - 1)},{ix(v - 1)},{ix(u + 1)},{ix(v + 1)}"]
        cmd += ["--resize", f"{a.tile}x{a.tile}"]
    rows = (len(anns) + a.columns - 1) // a.columns
    cmd += ["--mosaic:pad=2", f"{a.columns}x{rows}", "-d", "uint8", "-o", a.out]
    subprocess.run(cmd, check=True)


if __name__ == "__main__":
    main()
