#!/usr/bin/env python3
# SPDX-License-Identifier: Apache-2.0
"""Reads an OpenCue job spec with Python's XML parser, puts frame numbers and names in for
Cuebot's substitution tokens as Cuebot does, and splits the layer's command with shlex as RQD's
shell would: prints the job's name, show, shot and user ("name", "show", ...) and the command's
words ("command"), each value as x followed by its bytes in hex. Exits non-zero when the file is
not well-formed XML.

usage: read_opencue_spec.py SPEC
"""
import shlex
import sys
import xml.etree.ElementTree as ET


def hexed(text):
    return 'x' + text.encode('utf-8').hex()


def main():
    root = ET.parse(sys.argv[1]).getroot()
    job = root.find('job')
    layer = job.find('layers/layer')
    for key in ('show', 'shot', 'user'):
        print(key, hexed(root.find(key).text or ''))
    print('name', hexed(job.get('name')))
    command = layer.find('cmd').text
    # Cuebot's tokens, in the order it replaces them, for the first chunk of 1-20 in fives.
    for token, value in (('#ZFRAME#', '0001'), ('#IFRAME#', '1'), ('#FRAME_START#', '1'),
                         ('#FRAME_END#', '5'), ('#FRAME_CHUNK#', '5'),
                         ('#LAYER#', layer.get('name')), ('#JOB#', job.get('name')),
                         ('#FRAMESPEC#', '1-5'), ('#FRAME#', '0001-' + layer.get('name'))):
        command = command.replace(token, value)
    print('command', ' '.join(hexed(w) for w in shlex.split(command)))


main()
