"""The page of `spacedyn view` in headless Chromium: its screenshot is not blank and shows the
arm (the links' colour, in the scene's part of the page). The PNG is decoded here with zlib and
struct only (Chromium writes plain 8-bit RGB or RGBA, not interlaced)."""

import os
import struct
import subprocess
import zlib

import pytest

CHROMIUM = "/usr/bin/chromium"
WIDTH, HEIGHT = 1000, 640


def decode_png(data):
    """(width, height, rows): rows of (r, g, b) tuples of an 8-bit RGB/RGBA PNG."""
    assert data[:8] == b"\x89PNG\r\n\x1a\n", "not a PNG"
    pos, idat, header = 8, b"", None
    while pos < len(data):
        length, kind = struct.unpack(">I4s", data[pos:pos + 8])
        body = data[pos + 8:pos + 8 + length]
        pos += 12 + length
        if kind == b"IHDR":
            header = struct.unpack(">IIBBBBB", body)
        elif kind == b"IDAT":
            idat += body
        elif kind == b"IEND":
            break
    width, height, depth, colour, _, _, interlace = header
    assert depth == 8 and colour in (2, 6) and interlace == 0, header
    bpp = 3 if colour == 2 else 4
    raw = zlib.decompress(idat)
    stride = width * bpp
    rows, previous = [], bytearray(stride)
    for y in range(height):
        start = y * (stride + 1)
        kind, line = raw[start], bytearray(raw[start + 1:start + 1 + stride])
        for i in range(stride):
            a = line[i - bpp] if i >= bpp else 0
            b = previous[i]
            c = previous[i - bpp] if i >= bpp else 0
            if kind == 1:
                line[i] = (line[i] + a) & 255
            elif kind == 2:
                line[i] = (line[i] + b) & 255
            elif kind == 3:
                line[i] = (line[i] + (a + b) // 2) & 255
            elif kind == 4:
                p = a + b - c
                pa, pb, pc = abs(p - a), abs(p - b), abs(p - c)
                line[i] = (line[i] + (a if pa <= pb and pa <= pc else b if pb <= pc else c)) & 255
            else:
                assert kind == 0, kind
        rows.append([tuple(line[x * bpp:x * bpp + 3]) for x in range(width)])
        previous = line
    return width, height, rows


def is_arm(pixel):
    """The links' orange (0xff8c1a) under the scene's lights: red over green over blue."""
    r, g, b = pixel
    return r > 120 and g > 50 and r - g > 50 and g - b > 30


def screenshot(cli_path, tmp_path, fragment):
    run = subprocess.run([cli_path, "teleop", "--law", "sc_nsm", "--config", "1", "--t-max",
                          "0.4", "--out", str(tmp_path / "run.csv")],
                         capture_output=True, text=True, timeout=120, check=False)
    assert run.returncode == 0, run.stderr
    view = subprocess.run([cli_path, "view", str(tmp_path / "run.csv"), "--model", "rrc7"],
                          capture_output=True, text=True, timeout=120, check=False)
    assert view.returncode == 0, view.stderr
    shot = tmp_path / "shot.png"
    subprocess.run([CHROMIUM, "--headless", "--no-sandbox", "--disable-gpu",
                    "--use-gl=swiftshader", "--enable-unsafe-swiftshader",
                    f"--user-data-dir={tmp_path / 'profile'}", f"--window-size={WIDTH},{HEIGHT}",
                    f"--screenshot={shot}", f"file://{tmp_path / 'run.html'}#{fragment}"],
                   capture_output=True, timeout=120, check=False)
    assert shot.exists(), "chromium wrote no screenshot"
    return decode_png(shot.read_bytes())


@pytest.mark.skipif(not os.access(CHROMIUM, os.X_OK), reason=f"{CHROMIUM} is not installed")
def test_screenshot_is_not_blank_and_shows_the_arm(cli_path, tmp_path):
    width, height, rows = screenshot(cli_path, tmp_path, "t=0.2")
    assert (width, height) == (WIDTH, HEIGHT)
    pixels = [p for row in rows for p in row]
    background = rows[height // 2][5]
    assert sum(p != background for p in pixels) > 0.05 * len(pixels), "blank"
    assert len(set(pixels)) > 200, "too few colours for a lit scene and plots"
    arm = [(x, y) for y, row in enumerate(rows) for x, p in enumerate(row) if is_arm(p)]
    assert len(arm) > 150, f"{len(arm)} arm-coloured pixels"
    # in the 3-D scene (the left part of the page), not in the plots or the bar
    assert all(x < 0.75 * width and y > 30 for x, y in arm)
    assert not is_arm(background)


def test_png_decoder_reads_a_known_image():
    # a 2 x 2 RGB image, rows filtered with Sub and Paeth: the decoder the test above relies on
    rows = [(1, bytes([10, 20, 30, 5, 5, 5])), (4, bytes([1, 2, 3, 250, 250, 250]))]
    raw = b"".join(bytes([f]) + line for f, line in rows)
    chunk = lambda kind, body: (struct.pack(">I", len(body)) + kind + body +
                                struct.pack(">I", zlib.crc32(kind + body)))
    png = (b"\x89PNG\r\n\x1a\n" + chunk(b"IHDR", struct.pack(">IIBBBBB", 2, 2, 8, 2, 0, 0, 0))
           + chunk(b"IDAT", zlib.compress(raw)) + chunk(b"IEND", b""))
    width, height, pixels = decode_png(png)
    assert (width, height) == (2, 2)
    assert pixels[0] == [(10, 20, 30), (15, 25, 35)]
    # Paeth: a = left, b = up, c = up-left; first pixel: a = c = 0, so b
    assert pixels[1][0] == (11, 22, 33)
    # second: a = (11, 22, 33), b = (15, 25, 35), c = (10, 20, 30): p = a + b - c, nearest b
    assert pixels[1][1] == ((250 + 15) & 255, (250 + 25) & 255, (250 + 35) & 255)
