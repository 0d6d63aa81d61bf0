#!/bin/sh
# Print the absolute path of a Python X.Y interpreter (the argument, e.g. 3.13): `pythonX.Y` on
# PATH if it runs, else pyenv's (its shim for a version that is installed but not selected
# does not run). Exit status 1 with a message saying how to get one if there is none.
version="$1"
if command -v "python$version" >/dev/null 2>&1; then
    found=$("python$version" -c 'import sys; print(sys.executable)' 2>/dev/null) && {
        echo "$found"
        exit 0
    }
fi
if command -v pyenv >/dev/null 2>&1; then
    for installed in $(pyenv versions --bare 2>/dev/null | grep "^$version"); do
        candidate="$(pyenv root)/versions/$installed/bin/python$version"
        if [ -x "$candidate" ]; then
            echo "$candidate"
            exit 0
        fi
    done
fi
echo "Python $version is needed: install it (e.g. 'pyenv install $version') so that" \
     "python$version or pyenv finds it" >&2
exit 1
