"""Checks for report_in_browser.sh: reads an output folder (poses.jsonl, traces.jsonl), the status
report.html wrote into the DOM Chromium dumped, and Chromium's screenshot (PNG, decoded here).

  report_in_browser.py probe-of DIR                      prints PARTICLE,BODY,TIME to probe
  report_in_browser.py replay DIR DOM PROBE_DOM SCREENSHOT   (PROBE_DOM "-": no probe; contact events expected)
  report_in_browser.py summary-only DIR DOM
  report_in_browser.py ready-time DOM                   prints the page's load_ms (navigation to ready) as JSON
"""
import base64
import html
import json
import re
import struct
import sys
import zlib

BACKGROUND = (0xDF, 0xE6, 0xEA)  # the scene's clear colour (html_report_page.hpp)


def fail(message):
    print("FAILED: " + message)
    sys.exit(1)


def status_of(dom_file):
    text = open(dom_file, encoding="utf-8").read()
    found = re.search(r'<pre id="partrace-status">([^<]*)</pre>', text)
    if not found or not found.group(1):
        fail(dom_file + ": the page wrote no status (it did not get ready)")
    status = json.loads(html.unescape(found.group(1)))
    if not status.get("ready"):
        fail(dom_file + ": status is not ready: " + found.group(1))
    return status


def pose_records(folder):
    records = []
    with open(folder + "/poses.jsonl", encoding="utf-8") as lines:
        for line in lines:
            record = json.loads(line)
            data = base64.b64decode(record["poses"])
            record["values"] = struct.unpack("<%df" % (len(data) // 4), data)
            records.append(record)
    return records


def trace_records(folder):
    with open(folder + "/traces.jsonl", encoding="utf-8") as lines:
        next(lines)  # the header
        return {record["index"]: record for record in map(json.loads, lines)}


def check_searches(folder, dom, status):
    """Fails unless the page shows the search results of every group summary.json has them for."""
    with open(folder + "/summary.json", encoding="utf-8") as summary:
        groups = json.load(summary)["groups"]
    searched = sum(1 for g in groups if g.get("failure_probability") or g.get("boundaries"))
    if status.get("search_groups") != searched:
        fail("%s shows search results for %s groups, summary.json has them for %d" % (dom, status.get("search_groups"), searched))
    if searched and "Search: " not in open(dom, encoding="utf-8").read():
        fail(dom + ": the search results are missing from the summary")
    return searched


def png_pixels(path):
    """(width, height, rows of (r, g, b)) of an 8-bit RGB or RGBA PNG."""
    data = open(path, "rb").read()
    if data[:8] != b"\x89PNG\r\n\x1a\n":
        fail(path + " is not a PNG")
    position, idat, header = 8, b"", None
    while position < len(data):
        length, kind = struct.unpack(">I4s", data[position:position + 8])
        chunk = data[position + 8:position + 8 + length]
        if kind == b"IHDR":
            header = struct.unpack(">IIBBBBB", chunk)
        elif kind == b"IDAT":
            idat += chunk
        position += 12 + length
    width, height, depth, colour, _, _, interlace = header
    if depth != 8 or colour not in (2, 6) or interlace:
        fail(path + ": expected an 8-bit RGB(A) PNG without interlacing")
    channels = 3 if colour == 2 else 4
    raw = zlib.decompress(idat)
    stride = width * channels
    rows, previous = [], bytearray(stride)
    for y in range(height):
        start = y * (stride + 1)
        kind, line = raw[start], bytearray(raw[start + 1:start + 1 + stride])
        for x in range(stride):
            left = line[x - channels] if x >= channels else 0
            up = previous[x]
            upper_left = previous[x - channels] if x >= channels else 0
            if kind == 1:
                line[x] = (line[x] + left) & 255
            elif kind == 2:
                line[x] = (line[x] + up) & 255
            elif kind == 3:
                line[x] = (line[x] + (left + up) // 2) & 255
            elif kind == 4:
                estimate = left + up - upper_left
                pa, pb, pc = abs(estimate - left), abs(estimate - up), abs(estimate - upper_left)
                line[x] = (line[x] + (left if pa <= pb and pa <= pc else up if pb <= pc else upper_left)) & 255
        rows.append([tuple(line[x:x + 3]) for x in range(0, stride, channels)])
        previous = line
    return width, height, rows


def probe_of(folder):
    records = pose_records(folder)
    traces = trace_records(folder)
    failing = [r for r in records if traces[r["index"]]["outcome"] != "success"]
    record = (failing or records)[-1]
    times = record["times"]
    print("%d,%d,%r" % (record["index"], len(record["bodies"]) - 1, times[len(times) // 2]))


def check_replay(folder, dom, probe_dom, screenshot):
    records = pose_records(folder)
    by_index = {r["index"]: r for r in records}
    traces = trace_records(folder)
    status = status_of(dom)
    if not status.get("replay") or not status.get("webgl"):
        fail(dom + ": no replay drawn: " + json.dumps(status))
    if status["particles_listed"] + status["left_out"] != len(records):
        fail("%s lists %d particles and left out %d, poses.jsonl holds %d" % (dom, status["particles_listed"], status["left_out"], len(records)))
    expected_bodies = sum(len(by_index[i]["bodies"]) for i in status["shown"])
    if status["bodies_drawn"] != expected_bodies or expected_bodies == 0:
        fail("%s draws %d bodies, its shown particles %s have %d" % (dom, status["bodies_drawn"], status["shown"], expected_bodies))
    first = min(traces)
    if first not in status["shown"]:
        fail("%s does not show the nominal particle %d: %s" % (dom, first, status["shown"]))
    searched = check_searches(folder, dom, status)
    selected_events = len(traces[status["timeline_particle"]]["events"])
    if status["timeline_events"] != selected_events:
        fail("%s marks %d events for particle %d, traces.jsonl has %d" % (dom, status["timeline_events"], status["timeline_particle"], selected_events))
    if probe_dom == "-":
        if selected_events == 0:
            fail("%s: particle %d has no contact events to list" % (dom, status["timeline_particle"]))
        check_screenshot(screenshot, status)
        print("%s: %d particles listed, %d bodies drawn, %d events on the timeline, %d groups with search results"
              % (folder, len(records), expected_bodies, selected_events, searched))
        return
    probe = status_of(probe_dom).get("probe")
    if not probe or "error" in probe:
        fail(probe_dom + ": no probe in the status: " + json.dumps(probe))
    record = by_index[probe["particle"]]
    body = record["bodies"].index(probe["body"])
    sample = record["times"].index(probe["sample_time"])
    if probe["sample_time"] != probe["time"]:
        fail("probe at %r shows the sample of %r" % (probe["time"], probe["sample_time"]))
    offset = (sample * len(record["bodies"]) + body) * 7
    position = record["values"][offset:offset + 3]
    quaternion = record["values"][offset + 3:offset + 7]
    for drawn, recorded in zip(probe["position"], position):
        if abs(drawn - recorded) > 1e-7 * max(1.0, abs(recorded)):
            fail("probe body %s at %r s drawn at %s, recorded at %s" % (probe["body"], probe["time"], probe["position"], position))
    sign = 1.0 if sum(a * b for a, b in zip(probe["quaternion"], quaternion)) >= 0 else -1.0
    if max(abs(sign * a - b) for a, b in zip(probe["quaternion"], quaternion)) > 1e-6:
        fail("probe body %s drawn with quaternion %s, recorded %s" % (probe["body"], probe["quaternion"], quaternion))
    drawn_share = check_screenshot(screenshot, status)
    print("%s: %d particles listed, %d bodies drawn, %d events on the timeline, %d groups with search results, probe %s at %r s "
          "matches, %.0f %% of the scene drawn" % (folder, len(records), expected_bodies, selected_events, searched, probe["body"], probe["time"],
                                                   100.0 * drawn_share))


def check_screenshot(screenshot, status):
    """Fails when the scene area of the screenshot is blank; returns the share of pixels drawn."""
    width, height, rows = png_pixels(screenshot)
    x0, y0, w, h = (int(round(v)) for v in status["scene_rect"])
    region = [rows[y][x] for y in range(max(y0, 0), min(y0 + h, height)) for x in range(max(x0, 0), min(x0 + w, width))]
    if not region:
        fail("the scene rectangle %s is outside the %dx%d screenshot" % (status["scene_rect"], width, height))
    drawn = sum(1 for p in region if max(abs(a - b) for a, b in zip(p, BACKGROUND)) > 8)
    colours = len(set(region))
    if drawn < 0.05 * len(region) or colours < 16:
        fail("%s: the scene looks blank (%d of %d pixels differ from the background, %d colours)" % (screenshot, drawn, len(region), colours))
    return drawn / len(region)


def check_summary_only(folder, dom):
    status = status_of(dom)
    if status.get("replay") or "poses.jsonl" not in status.get("why_no_replay", ""):
        fail(dom + ": expected a summary-only report saying there is no poses.jsonl: " + json.dumps(status))
    text = open(dom, encoding="utf-8").read()
    if "Group 0" not in text or "Contact-sequence clusters" not in text:
        fail(dom + ": the summary tables are missing")
    searched = check_searches(folder, dom, status)
    print("%s: summary only (%s), %d groups with search results" % (folder, status["why_no_replay"], searched))


if __name__ == "__main__":
    command = sys.argv[1] if len(sys.argv) > 1 else ""
    if command == "probe-of" and len(sys.argv) == 3:
        probe_of(sys.argv[2])
    elif command == "replay" and len(sys.argv) == 6:
        check_replay(*sys.argv[2:])
    elif command == "ready-time" and len(sys.argv) == 3:
        print(json.dumps({"dom": sys.argv[2], "ready_ms": status_of(sys.argv[2])["load_ms"]}))
    elif command == "summary-only" and len(sys.argv) == 4:
        check_summary_only(*sys.argv[2:])
    else:
        fail(__doc__)
