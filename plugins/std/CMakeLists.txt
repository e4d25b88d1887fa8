# standard plugin
