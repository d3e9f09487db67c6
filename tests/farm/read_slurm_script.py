#!/usr/bin/env python3
# SPDX-License-Identifier: Apache-2.0
"""Reads an sbatch script with Python's shlex, a second reading of Crease's quoting that shares
no code with it: one output line per `#SBATCH` line ("directive" and its words; sbatch reads
double quotes and backslashes in them as a POSIX shell reads them in double quotes) and one per
shell command ("command" and its words; a quotation may run over lines). Each word is printed as
x followed by its bytes in hex, so any byte comes back exactly.

usage: read_slurm_script.py SCRIPT
"""
import shlex
import sys


def words_text(words):
    return ' '.join('x' + w.encode('utf-8', 'surrogateescape').hex() for w in words)


def main():
    with open(sys.argv[1], 'rb') as f:
        text = f.read().decode('utf-8', 'surrogateescape')
    pending = ''
    for line in text.split('\n'):
        if not pending and line.startswith('#SBATCH'):
            print('directive', words_text(shlex.split(line[len('#SBATCH'):], comments=True)))
            continue
        pending += line + '\n'
        try:
            words = shlex.split(pending, comments=True)
        except ValueError:  # a quotation still open: the command goes on
            continue
        pending = ''
        if words:
            print('command', words_text(words))
    if pending:
        sys.exit('a quotation is still open at the end of the script')


main()
